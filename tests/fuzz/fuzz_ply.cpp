// libFuzzer: the PLY reader. A cloud that loads must be consistent and
// finite; an error must name the file.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "wavanim/base/error.h"
#include "wavanim/capture/ply_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    wavanim::capture::PlyReadOptions options;
    options.max_points = 1 << 20;
    const wavanim::capture::PointCloud cloud =
        wavanim::capture::ParsePly(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.ply", options);
    if (!cloud.Validate().empty()) __builtin_trap();
  } catch (const wavanim::ImportError& e) {
    if (std::string_view(e.what()).find("fuzz.ply") == std::string_view::npos) __builtin_trap();
  }
  return 0;
}
