// libFuzzer: the .wprior reader. The checksum is recomputed over the mutated
// bytes first, so mutations reach the field validation behind it.
#include <cstddef>
#include <cstdint>
#include <cmath>
#include <cstring>
#include <string_view>
#include <string>

#include "wavanim/base/error.h"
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
    // A prior that loads gives finite energies and gradients where a solve
    // starts (the origin and the first component's mean).
    wavanim::MfaModel::Workspace w;
    Eigen::VectorXd g;
    for (const Eigen::VectorXd& x : {Eigen::VectorXd(Eigen::VectorXd::Zero(asset.mfa.dimension())), asset.mfa.components()[0].mean}) {
      const double e = asset.mfa.NegLogDensity(x, &g, w);
      if (!std::isfinite(e) || !g.allFinite()) __builtin_trap();
    }
  } catch (const wavanim::ImportError& e) {
    if (std::string_view(e.what()).find("fuzz.wprior") == std::string_view::npos) __builtin_trap();
  }
  return 0;
}
