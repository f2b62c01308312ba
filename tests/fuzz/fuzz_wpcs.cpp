// libFuzzer: the .wpcs stream reader. The CRC is recomputed over the mutated
// bytes first, so mutations reach the validation behind it; a stream that
// loads must decode every frame into finite points.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "wavanim/base/error.h"
#include "wavanim/capture/cloud_stream.h"
#include "wavanim/runtime/crc32.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (bytes.size() >= 8) {
    const std::uint32_t crc = wavanim::Crc32(bytes.data(), bytes.size() - 4);
    std::memcpy(bytes.data() + bytes.size() - 4, &crc, 4);
  }
  try {
    const wavanim::capture::CloudStreamReader reader(bytes, "fuzz.wpcs");
    for (int f = 0; f < reader.frame_count() && f < 4; ++f) {
      if (!reader.DecodeFrame(f).Validate().empty()) __builtin_trap();
      if (!reader.DecodeFrameWithoutResiduals(f).Validate().empty()) __builtin_trap();
    }
  } catch (const wavanim::ImportError& e) {
    if (std::string_view(e.what()).find("fuzz.wpcs") == std::string_view::npos) __builtin_trap();
  }
  return 0;
}
