// libFuzzer: the .wsynth reader. The checksum is recomputed over the mutated
// bytes first, so mutations reach the field validation behind it; a model
// that loads must synthesize finite unit-quaternion poses.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "wavanim/base/error.h"
#include "wavanim/runtime/crc32.h"
#include "wavanim/synthesis/motion_synthesizer.h"
#include "wavanim/synthesis/synthesis_asset.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (bytes.size() >= 40) {
    const std::uint32_t crc = wavanim::Crc32(bytes.data(), bytes.size() - 8);
    std::memcpy(bytes.data() + bytes.size() - 8, &crc, 4);
  }
  try {
    const wavanim::SynthesisModel model = wavanim::ReadSynthesisAsset(bytes, "fuzz.wsynth");
    wavanim::MotionSynthesizer synth(model);
    std::vector<float> frame(model.channels.size());
    for (int f = 0; f < 8; ++f) {
      for (std::size_t c = 0; c < frame.size(); ++c) frame[c] = static_cast<float>(model.sensor_mean[static_cast<Eigen::Index>(c)] + (f - 4) * 0.5);
      const std::span<const double> pose = synth.Push(frame);
      for (std::size_t i = 0; i + 3 < pose.size(); i += 4) {
        const double n = pose[i] * pose[i] + pose[i + 1] * pose[i + 1] + pose[i + 2] * pose[i + 2] + pose[i + 3] * pose[i + 3];
        if (!(std::abs(n - 1.0) < 1e-6)) __builtin_trap();
      }
    }
  } catch (const wavanim::ImportError& e) {
    if (std::string_view(e.what()).find("fuzz.wsynth") == std::string_view::npos) __builtin_trap();
  }
  return 0;
}
