#include "wavanim/capture/cloud_files.h"

#include <algorithm>

#include "wavanim/base/atomic_file.h"
#include "wavanim/base/error.h"
#include "wavanim/bake/folder_walk.h"
#include "wavanim/capture/normal_estimation.h"
#include "wavanim/capture/pcd_io.h"
#include "wavanim/capture/ply_io.h"

namespace wavanim::capture {

PointCloud ReadCloudFile(const std::string& path, bool estimate_normals) {
  const std::string ext = LowerExtension(path);
  PointCloud cloud;
  NormalEstimationOptions normals;
  if (ext == ".ply") {
    cloud = ReadPlyFile(path);
  } else if (ext == ".pcd") {
    PcdCloud pcd = ReadPcdFile(path);
    normals.viewpoint = pcd.viewpoint;
    cloud = std::move(pcd.cloud);
  } else {
    throw Error(path + ": not a point-cloud file (expected .ply or .pcd)");
  }
  if (estimate_normals && !cloud.has_normals()) EstimateNormals(&cloud, normals);
  return cloud;
}

std::vector<std::filesystem::path> CloudFrames(const std::filesystem::path& folder) {
  std::vector<std::filesystem::path> frames;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::string ext = LowerExtension(entry.path());
    if (entry.is_regular_file() && (ext == ".ply" || ext == ".pcd") && !IsOutputTemporary(entry.path().filename().string()))
      frames.push_back(entry.path());
  }
  if (ec) throw Error(folder.string() + ": " + ec.message());
  if (frames.empty()) throw Error(folder.string() + ": no .ply or .pcd frames");
  std::sort(frames.begin(), frames.end());
  return frames;
}

}  // namespace wavanim::capture
