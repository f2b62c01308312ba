// PCD point clouds, the Point Cloud Library's format (docs/capture.md#files):
// DATA ascii, binary and binary_compressed (LZF). Fields x y z are required;
// normal_x/y/z and rgb (packed float) or rgba (packed uint) are read when
// present, other fields skipped. A point whose x, y or z is NaN is a pixel
// without a measurement in an organised (depth-image) cloud, as PCL writes
// them: it is left out and counted. An infinite value, a truncated file or a
// size that does not add up is an ImportError naming the file and place.
#pragma once

#include <string>
#include <string_view>

#include "wavanim/capture/point_cloud.h"

namespace wavanim::capture {

struct PcdCloud {
  PointCloud cloud;
  std::uint64_t width = 0, height = 0;  // as declared (height > 1: organised)
  std::uint64_t missing = 0;            // NaN points left out
  glm::vec3 viewpoint{0.0f};            // VIEWPOINT translation: where the sensor was
};

PcdCloud ParsePcd(std::string_view bytes, const std::string& file, std::uint64_t max_points = 50'000'000);
PcdCloud ReadPcdFile(const std::string& path, std::uint64_t max_points = 50'000'000);

}  // namespace wavanim::capture
