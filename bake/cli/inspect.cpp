#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "arguments.h"
#include "commands.h"
#include "wavanim/bake/clip_summary.h"
#include "wavanim/bake/folder_walk.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/base/text_scanner.h"
#include "wavanim/capture/cloud_stream.h"
#include "wavanim/capture/pcd_io.h"
#include "wavanim/capture/ply_io.h"

namespace wavanim::cli {

namespace {

// Point clouds and point-cloud streams: what they hold, as JSON.
nlohmann::ordered_json CloudSummary(const std::string& path, const std::string& ext) {
  nlohmann::ordered_json j;
  j["path"] = path;
  if (ext == ".wpcs") {
    const capture::CloudStreamReader reader(ReadFileBytes(path), path);
    const capture::PointCloud first = reader.DecodeFrame(0);
    j["format"] = "wpcs";
    j["frames"] = reader.frame_count();
    j["sample_rate"] = reader.sample_rate();
    j["residual_percent"] = reader.residual_percent();
    j["joints"] = reader.motion().skeleton->joint_count();
    j["bytes"] = std::filesystem::file_size(path);
    j["points_in_frame_0"] = first.size();
    return j;
  }
  capture::PointCloud cloud;
  if (ext == ".pcd") {
    const capture::PcdCloud pcd = capture::ReadPcdFile(path);
    j["format"] = "pcd";
    j["width"] = pcd.width, j["height"] = pcd.height, j["missing_points"] = pcd.missing;
    cloud = pcd.cloud;
  } else {
    j["format"] = "ply";
    cloud = capture::ReadPlyFile(path);
  }
  j["points"] = cloud.size();
  j["normals"] = cloud.has_normals();
  j["colours"] = cloud.has_colors();
  const capture::Box box = capture::BoundingBox(cloud.positions);
  j["bounding_box_m"] = {{"min", {box.min.x, box.min.y, box.min.z}}, {"max", {box.max.x, box.max.y, box.max.z}}, {"diagonal", box.diagonal()}};
  return j;
}

}  // namespace

int Inspect(const std::vector<std::string>& argv) {
  std::set<std::string> valued = kImportOptionNames;
  const Arguments args(argv, valued, {});
  if (args.help()) {
    std::printf("usage: wavanim inspect FILE [import options]\n\n"
                "Prints a JSON summary of FILE (.bvh, .amc, .asf, .gltf, .glb, .sjson): format, joints, frames,\n"
                "sample rate, duration, channels, animated channels and the length unit with the reason for it.\n"
                "Point clouds (.ply, .pcd): points, normals, colours, bounding box; streams (.wpcs): frames, rate,\n"
                "residual level, joints, bytes.\n\n%s",
                kImportOptionsHelp);
    return 0;
  }
  if (args.positional().size() != 1) throw UsageError("expected exactly one FILE");
  const std::string ext = LowerExtension(args.positional()[0]);
  if (ext == ".ply" || ext == ".pcd" || ext == ".wpcs") {
    std::printf("%s\n", CloudSummary(args.positional()[0], ext).dump(2).c_str());
    return 0;
  }
  const ImportedClip clip = ImportClip(args.positional()[0], ImportOptionsFrom(args));
  std::printf("%s\n", ClipSummaryJson(clip).c_str());
  return 0;
}

}  // namespace wavanim::cli
