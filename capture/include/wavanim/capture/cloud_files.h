// Point-cloud files by extension (.ply, .pcd), normals estimated where the
// file has none, and the frames of a capture folder in name order.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "wavanim/capture/point_cloud.h"

namespace wavanim::capture {

// Throws ImportError for a bad file, Error for an unknown extension.
PointCloud ReadCloudFile(const std::string& path, bool estimate_normals = true);

// The .ply and .pcd files directly in `folder`, sorted by name; throws
// wavanim::Error when there are none.
std::vector<std::filesystem::path> CloudFrames(const std::filesystem::path& folder);

}  // namespace wavanim::capture
