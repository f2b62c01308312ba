// wavanim synth-cloud and track-cloud: synthetic depth-camera captures of a
// clip, and a skeleton tracked through a folder of point-cloud frames
// (docs/capture.md).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "arguments.h"
#include "capture_inputs.h"
#include "commands.h"
#include "wavanim/base/atomic_file.h"
#include "wavanim/bake/export/bvh.h"
#include "wavanim/bake/import/gltf_mesh.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/bake/retarget.h"
#include "wavanim/base/text_scanner.h"
#include "wavanim/bake/metrics.h"
#include "wavanim/capture/articulated_icp.h"
#include "wavanim/capture/cloud_files.h"
#include "wavanim/capture/cloud_stream.h"
#include "wavanim/capture/cloud_synthesis.h"
#include "wavanim/capture/ply_io.h"
#include "wavanim/capture/skinned_surface.h"
#include "wavanim/bake/pose_clip_writer.h"
#include "wavanim/runtime/local_pose.h"

namespace wavanim::cli {

namespace {

std::string FrameName(int f) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05d.ply", f);
  return name;
}

}  // namespace

int SynthCloud(const std::vector<std::string>& argv) {
  std::set<std::string> valued = kImportOptionNames;
  valued.insert({"output", "points", "cameras", "noise", "drop", "holes", "seed", "fps", "frames", "first", "mesh"});
  const Arguments args(argv, valued, {});
  if (args.help()) {
    std::printf(
        "usage: wavanim synth-cloud CLIP -o FRAMES/ [--mesh M.glb] [--points 10000] [--drop 0.75] [--noise 0]\n"
        "                           [--cameras 10] [--holes 0.02] [--fps 30] [--first 0] [--frames N] [--seed 1]\n\n"
        "Point clouds of the clip's skeleton dressed in capsules around its bones (or, with --mesh, of a skinned glTF\n"
        "character, the clip retargeted onto its skeleton when it is another one), seen by depth cameras on a ring\n"
        "around the subject (docs/capture.md#synthetic-captures): --points visible surface points per frame, of\n"
        "which --drop are removed at random (the paper: 10 000 and 75 %%), depth noise --noise CM along each camera\n"
        "ray, --holes of each camera's image tiles lost. Writes FRAMES/frame_NNNNN.ply (x y z nx ny nz red green\n"
        "blue), FRAMES/truth.bvh (the clip at --fps: the ground truth) and FRAMES/cameras.json.\n\n%s",
        kImportOptionsHelp);
    return 0;
  }
  if (args.positional().size() != 1) throw UsageError("expected exactly one CLIP");
  const auto output = args.value("output");
  if (!output) throw UsageError("missing -o FRAMES/");
  capture::CloudSynthesisOptions options;
  options.points = IntegerOption(args, "points", options.points, 1, 10'000'000);
  options.cameras = IntegerOption(args, "cameras", options.cameras, 1, 64);
  options.noise_cm = args.number("noise", options.noise_cm);
  options.drop = args.number("drop", options.drop);
  options.holes = args.number("holes", options.holes);
  options.seed = static_cast<std::uint64_t>(args.number("seed", 1));
  if (!(options.noise_cm >= 0 && options.noise_cm <= 100)) throw UsageError("--noise must be in [0, 100] cm");
  if (!(options.drop >= 0 && options.drop < 1)) throw UsageError("--drop must be in [0, 1)");
  if (!(options.holes >= 0 && options.holes < 1)) throw UsageError("--holes must be in [0, 1)");
  const double fps = args.number("fps", 30.0);
  if (!(fps > 0 && fps <= 1000)) throw UsageError("--fps must be in (0, 1000]");

  ImportedClip source = ImportClip(args.positional()[0], ImportOptionsFrom(args));
  std::optional<capture::SkinnedSurface> mesh;
  if (const auto mesh_path = args.value("mesh")) {
    ImportOptions mesh_options = ImportOptionsFrom(args);
    mesh_options.gltf_animation.clear();
    const ImportedClip character = ImportClip(*mesh_path, mesh_options);
    mesh.emplace(ReadGltfSkinnedMeshes(character), *mesh_path);
    if (character.clip.skeleton->LayoutHash() != source.clip.skeleton->LayoutHash()) {
      RetargetMap map;
      try {
        map = FindRetargetMap(*source.clip.skeleton, *character.clip.skeleton);
      } catch (const Error& e) {
        throw Error(std::string(e.what()) + "; retarget the clip first: wavanim retarget " + args.positional()[0] + " --onto " + *mesh_path +
                    " --map T=S,... -o CLIP_ON_MESH.bvh");
      }
      source.clip = RetargetClip(source.clip, character.clip.skeleton, map);
      std::fprintf(stderr, "retargeted %s onto the skeleton of %s\n", args.positional()[0].c_str(), mesh_path->c_str());
    }
    source.source = character.source;  // the truth is written on the character's skeleton, in its unit
  }
  Clip clip = capture::SubsampleClip(source.clip, fps);
  const int first = static_cast<int>(args.number("first", 0));
  if (first < 0 || first >= clip.frame_count) throw UsageError("--first must be a frame of the clip at --fps (0.." + std::to_string(clip.frame_count - 1) + ")");
  const int frames = args.value("frames") ? IntegerOption(args, "frames", 1, 1, clip.frame_count - first) : clip.frame_count - first;
  if (first > 0 || frames < clip.frame_count) clip = capture::ClipFrames(clip, first, frames);
  const capture::ArticulatedBody body = capture::ArticulatedBody::FromSkeleton(*clip.skeleton);
  // The cameras stand around the subject's mean position, on its floor.
  const std::vector<capture::DepthCamera> cameras = capture::RingOfCamerasAround(clip, body.height(), options.cameras, options.camera_distance);

  std::filesystem::create_directories(*output);
  OutputSet outputs;
  std::vector<glm::dmat4> model(static_cast<std::size_t>(clip.skeleton->joint_count()));
  std::size_t points = 0;
  for (int f = 0; f < clip.frame_count; ++f) {
    ComputeModelMatrices(clip, f, model);
    const capture::PointCloud cloud =
        mesh ? capture::SeenByCameras(mesh->Sample(model, std::max(3 * options.points, 1000), options.seed, static_cast<std::uint64_t>(f)), cameras, options,
                                      static_cast<std::uint64_t>(f))
             : capture::SynthesizeCloud(body, model, cameras, options, static_cast<std::uint64_t>(f));
    points += cloud.size();
    outputs.Add((std::filesystem::path(*output) / FrameName(f)).string(), capture::PlyBytes(cloud));
  }
  ImportedClip truth = source;
  truth.clip = clip;
  outputs.Add((std::filesystem::path(*output) / "truth.bvh").string(), ExportBvh(truth));
  outputs.Add((std::filesystem::path(*output) / "cameras.json").string(), capture::CamerasJson(cameras, clip.sample_rate, options));
  outputs.Commit();
  std::fprintf(stderr, "%d frames at %.4g Hz, %.0f points per frame of %s, %d cameras -> %s\n", clip.frame_count, clip.sample_rate,
               static_cast<double>(points) / clip.frame_count, mesh ? "the skinned mesh" : (std::to_string(body.links().size()) + " capsule links").c_str(),
               options.cameras, output->c_str());
  return 0;
}

int TrackCloud(const std::vector<std::string>& argv) {
  std::set<std::string> valued = kImportOptionNames;
  valued.insert({"output", "skeleton", "first-pose", "method", "fps"});
  valued.insert(kTrackerOptionNames.begin(), kTrackerOptionNames.end());
  const Arguments args(argv, valued, {"no-global", "quiet"});
  if (args.help()) {
    std::printf(
        "usage: wavanim track-cloud FRAMES/ --skeleton S -o motion.bvh [--first-pose P] [--method articulated|rigid]\n"
        "                           [--no-global] [--fps 30] [--quiet] [tracker options]\n\n"
        "Tracks the skeleton of S (a clip file: BVH, ASF/AMC, glTF, ...) through the .ply/.pcd frames of FRAMES/ in\n"
        "name order with ARTICP (docs/capture.md#tracking): the first frame is segmented into the skeleton's links at\n"
        "the first pose (frame 0 of P, or else S's rest pose fitted to the cloud), then every frame is fitted link by\n"
        "link from the root out, with the global second-moment check unless --no-global. --method rigid fits the\n"
        "whole body as one rigid ICP (the baseline). Frames are processed as they are read; the cost of each is\n"
        "printed. --fps: the rate of the motion written (default: cameras.json's in FRAMES/, else 30).\n\n%s\n%s",
        kTrackerOptionsHelp, kImportOptionsHelp);
    return 0;
  }
  if (args.positional().size() != 1) throw UsageError("expected exactly one FRAMES/ folder");
  const auto output = args.value("output");
  const auto skeleton_path = args.value("skeleton");
  if (!output) throw UsageError("missing -o motion.bvh");
  if (!skeleton_path) throw UsageError("missing --skeleton S");
  capture::TrackerOptions options = TrackerOptionsFrom(args);
  if (const auto m = args.value("method")) {
    if (*m == "articulated") options.method = capture::TrackingMethod::kArticulated;
    else if (*m == "rigid") options.method = capture::TrackingMethod::kRigid;
    else throw UsageError("--method must be articulated or rigid");
  }
  options.global_fit = !args.flag("no-global");

  const ImportOptions import = ImportOptionsFrom(args);
  ImportedClip skeleton = ImportClip(*skeleton_path, import);
  const std::vector<std::filesystem::path> frames = capture::CloudFrames(args.positional()[0]);
  double fps = 30.0;
  if (const std::filesystem::path cameras = std::filesystem::path(args.positional()[0]) / "cameras.json"; std::filesystem::exists(cameras)) {
    // synth-cloud's record of the frames: their rate.
    const nlohmann::json j = nlohmann::json::parse(ReadFileBytes(cameras.string(), 1 << 20), nullptr, false);
    if (j.is_discarded() || !j.is_object()) throw ImportError(cameras.string(), "", "not a JSON object");
    if (j.contains("rate")) {
      if (!j["rate"].is_number() || !(j["rate"].get<double>() > 0 && j["rate"].get<double>() <= 1000))
        throw ImportError(cameras.string(), "rate", "not a rate in (0, 1000] Hz");
      fps = j["rate"].get<double>();
    }
  }
  fps = args.number("fps", fps);
  if (!(fps > 0 && fps <= 1000)) throw UsageError("--fps must be in (0, 1000]");

  const Skeleton& s = *skeleton.clip.skeleton;
  const capture::ArticulatedBody body = capture::ArticulatedBody::FromSkeleton(s);
  const capture::PointCloud first = capture::ReadCloudFile(frames[0].string());
  std::vector<TransformT<double>> pose(static_cast<std::size_t>(s.joint_count()));
  if (const auto p = args.value("first-pose")) {
    const ImportedClip given = ImportClip(*p, import);
    if (given.clip.skeleton->LayoutHash() != s.LayoutHash()) throw UsageError("--first-pose " + *p + " is not on the skeleton of " + *skeleton_path);
    ClipFrameLocalPose<double>(given.clip, 0, pose);
  } else {
    pose = capture::FitFirstPose(s, body, first);
  }
  capture::ArticulatedTracker tracker(s, body, pose, first, options);
  Clip motion;
  motion.skeleton = skeleton.clip.skeleton;
  motion.sample_rate = fps;
  motion.Allocate(static_cast<int>(frames.size()));
  PoseClipWriter writer(&motion);
  tracker.LocalPose(pose);
  writer.Store(0, pose);
  double total_ms = 0.0;
  for (std::size_t f = 1; f < frames.size(); ++f) {
    const capture::PointCloud cloud = capture::ReadCloudFile(frames[f].string());
    tracker.Track(cloud);
    tracker.LocalPose(pose);
    writer.Store(static_cast<int>(f), pose);
    total_ms += tracker.stats().milliseconds;
    if (!args.flag("quiet"))
      std::fprintf(stderr, "%s: %zu points, %.2f ms, %d ICP iterations, %d links re-fitted, mean distance %.2f cm\n", frames[f].filename().string().c_str(),
                   cloud.size(), tracker.stats().milliseconds, tracker.stats().iterations, tracker.stats().refitted_links, 100.0 * tracker.stats().mean_distance);
  }
  ImportedClip out = skeleton;
  out.clip = std::move(motion);
  WriteFileAtomically(*output, ExportBvh(out));
  const double tracked = static_cast<double>(frames.size() - 1);
  std::fprintf(stderr, "%zu frames tracked on %zu links: %.2f ms per frame (%.0f fps) -> %s\n", frames.size(), body.links().size(),
               tracked > 0 ? total_ms / tracked : 0.0, total_ms > 0 ? 1000.0 * tracked / total_ms : 0.0, output->c_str());
  return 0;
}

}  // namespace wavanim::cli

namespace wavanim::cli {

int CompressCloud(const std::vector<std::string>& argv) {
  std::set<std::string> valued = kImportOptionNames;
  valued.insert({"output", "motion", "residuals"});
  valued.insert(kStreamOptionNames.begin(), kStreamOptionNames.end());
  const Arguments args(argv, valued, {});
  if (args.help()) {
    std::printf(
        "usage: wavanim compress-cloud FRAMES/ --motion motion.bvh -o S.wpcs [--residuals 100] [stream options]\n\n"
        "Codes the .ply/.pcd frames of FRAMES/ as a .wpcs stream (docs/format.md#wpcs): the first frame segmented into\n"
        "the links of the motion's skeleton at its first pose (the model), the motion baked by the wavelet codec\n"
        "(--motion-error CM, max virtual-vertex error), and per frame the residuals against the posed model on grids of\n"
        "--residuals %% of the model's cells (0: motion only; up to 400), radius in steps of --depth-step CM (8-bit PNG)\n"
        "and colour as JPEG at --jpeg-quality. The motion is what track-cloud wrote for these frames.\n\n%s\n%s",
        kStreamOptionsHelp, kImportOptionsHelp);
    return 0;
  }
  if (args.positional().size() != 1) throw UsageError("expected exactly one FRAMES/ folder");
  const auto output = args.value("output");
  const auto motion_path = args.value("motion");
  if (!output) throw UsageError("missing -o S.wpcs");
  if (!motion_path) throw UsageError("missing --motion motion.bvh");
  capture::CloudStreamOptions options = StreamOptionsFrom(args);
  options.residual_percent = static_cast<int>(args.number("residuals", options.residual_percent));
  if (options.residual_percent < 0 || options.residual_percent > 400) throw UsageError("--residuals must be in [0, 400]");
  const ImportedClip motion = ImportClip(*motion_path, ImportOptionsFrom(args));
  const std::vector<std::filesystem::path> paths = capture::CloudFrames(args.positional()[0]);
  if (static_cast<int>(paths.size()) != motion.clip.frame_count)
    throw UsageError(*motion_path + " has " + std::to_string(motion.clip.frame_count) + " frames for " + std::to_string(paths.size()) + " clouds");
  std::vector<capture::PointCloud> frames;
  for (const auto& p : paths) frames.push_back(capture::ReadCloudFile(p.string()));
  const capture::ArticulatedBody body = capture::ArticulatedBody::FromSkeleton(*motion.clip.skeleton);
  std::vector<glm::dmat4> model(static_cast<std::size_t>(motion.clip.skeleton->joint_count()));
  ComputeModelMatrices(motion.clip, 0, model);
  const std::vector<capture::PointCloud> links = body.LinkModels(frames[0], model, capture::TrackerOptions{}.max_distance);
  capture::CloudStreamReport report;
  const std::string bytes = capture::EncodeCloudStream(body, links, motion.clip, frames, options, &report);
  WriteFileAtomically(*output, bytes);
  std::fprintf(stderr, "%zu frames: %zu bytes (model %zu, motion %zu, residual radii %zu, residual colours %zu), %.0f bytes per frame, %.1f:1 against raw -> %s\n",
               frames.size(), report.bytes, report.model_bytes, report.motion_bytes, report.residual_depth_bytes, report.residual_colour_bytes,
               static_cast<double>(report.bytes) / frames.size(), report.ratio(), output->c_str());
  return 0;
}

int DecompressCloud(const std::vector<std::string>& argv) {
  const Arguments args(argv, {"output"}, {"no-residuals"});
  if (args.help()) {
    std::printf(
        "usage: wavanim decompress-cloud S.wpcs -o FRAMES/ [--no-residuals]\n\n"
        "Decodes a .wpcs stream into one binary PLY per frame (frame_NNNNN.ply) and the motion (motion.bvh);\n"
        "--no-residuals: the posed model alone, as a stream without residuals would give.\n");
    return 0;
  }
  if (args.positional().size() != 1) throw UsageError("expected exactly one S.wpcs");
  const auto output = args.value("output");
  if (!output) throw UsageError("missing -o FRAMES/");
  const std::string& path = args.positional()[0];
  const capture::CloudStreamReader reader(ReadFileBytes(path), path);
  std::filesystem::create_directories(*output);
  OutputSet outputs;
  for (int f = 0; f < reader.frame_count(); ++f) {
    const capture::PointCloud cloud = args.flag("no-residuals") ? reader.DecodeFrameWithoutResiduals(f) : reader.DecodeFrame(f);
    outputs.Add((std::filesystem::path(*output) / FrameName(f)).string(), capture::PlyBytes(cloud));
  }
  ImportedClip motion;
  motion.clip = reader.motion();
  motion.source.unit_in_metres = 0.01, motion.source.unit_name = "cm";
  outputs.Add((std::filesystem::path(*output) / "motion.bvh").string(), ExportBvh(motion));
  outputs.Commit();
  std::fprintf(stderr, "%d frames -> %s\n", reader.frame_count(), output->c_str());
  return 0;
}

}  // namespace wavanim::cli
