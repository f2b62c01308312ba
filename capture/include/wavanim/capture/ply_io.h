// PLY point clouds (docs/capture.md#files): ASCII, binary little- and
// big-endian. The vertex element's x y z are required; nx ny nz (or
// normal_x ...) and red green blue (or diffuse_*; uchar, ushort or float
// 0..1) are read when present; any other property and element (faces,
// alpha, confidence) is skipped. Every count and size is checked against the
// bytes of the file before anything is allocated; a non-finite coordinate,
// a truncated file or a lying count is an ImportError naming the file and
// the place.
#pragma once

#include <string>
#include <string_view>

#include "wavanim/capture/point_cloud.h"

namespace wavanim::capture {

struct PlyReadOptions {
  std::uint64_t max_points = 50'000'000;
};

PointCloud ParsePly(std::string_view bytes, const std::string& file, const PlyReadOptions& options = {});
PointCloud ReadPlyFile(const std::string& path, const PlyReadOptions& options = {});

// Binary little-endian PLY: x y z float, nx ny nz float when the cloud has
// normals, red green blue uchar when it has colours (the common layout).
std::string PlyBytes(const PointCloud& cloud);

}  // namespace wavanim::capture
