// libFuzzer: the PCD reader (ascii, binary, binary_compressed with LZF). A
// cloud that loads must be consistent and finite; an error must name the file.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "wavanim/base/error.h"
#include "wavanim/capture/pcd_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const wavanim::capture::PcdCloud pcd =
        wavanim::capture::ParsePcd(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.pcd", 1 << 20);
    if (!pcd.cloud.Validate().empty()) __builtin_trap();
  } catch (const wavanim::ImportError& e) {
    if (std::string_view(e.what()).find("fuzz.pcd") == std::string_view::npos) __builtin_trap();
  }
  return 0;
}
