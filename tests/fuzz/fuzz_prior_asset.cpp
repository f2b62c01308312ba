// libFuzzer: the .wprior reader. The checksum is recomputed over the mutated
// bytes first, so mutations reach the field validation behind it.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "wavanim/bake/error.h"
#include "wavanim/pose_prior/prior_asset.h"
#include "wavanim/runtime/crc32.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (bytes.size() >= 72) {
    const std::uint32_t crc = wavanim::Crc32(bytes.data(), bytes.size() - 8);
    std::memcpy(bytes.data() + bytes.size() - 8, &crc, 4);
  }
  try {
    const wavanim::PriorAsset asset = wavanim::ReadPriorAsset(bytes, "fuzz.wprior");
    wavanim::MfaModel::Workspace w;
    const Eigen::VectorXd x = Eigen::VectorXd::Zero(asset.mfa.dimension());
    Eigen::VectorXd g;
    (void)asset.mfa.NegLogDensity(x, &g, w);
  } catch (const wavanim::ImportError&) {
  }
  return 0;
}
