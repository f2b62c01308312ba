// wavanim eval-cloud: the capture module on synthetic captures of held-out
// clips (docs/capture.md): tracking error and speed per method and noise.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "arguments.h"
#include "capture_inputs.h"
#include "commands.h"
#include "draco_baseline.h"
#include "wavanim/base/atomic_file.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/bake/metrics.h"
#include "wavanim/capture/articulated_icp.h"
#include "wavanim/capture/capture_metrics.h"
#include "wavanim/capture/cloud_stream.h"
#include "wavanim/capture/cloud_synthesis.h"
#include "wavanim/runtime/local_pose.h"

namespace wavanim::cli {

namespace {

std::vector<double> NumberList(const std::string& text, const char* what) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(v)) throw UsageError(std::string(what) + ": '" + item + "' is not a number");
    out.push_back(v);
  }
  return out;
}

struct Method {
  std::string name;
  capture::TrackerOptions options;
};

}  // namespace

int EvalCloud(const std::vector<std::string>& argv) {
  std::set<std::string> valued = kImportOptionNames;
  valued.insert({"noise", "frames", "first", "fps", "points", "drop", "methods", "json", "seed", "residuals"});
  valued.insert(kTrackerOptionNames.begin(), kTrackerOptionNames.end());
  valued.insert(kStreamOptionNames.begin(), kStreamOptionNames.end());
  const Arguments args(argv, valued, {});
  if (args.help()) {
    std::printf(
        "usage: wavanim eval-cloud CLIPS... [--noise 0,0.5,1] [--frames 90] [--first 0] [--fps 30] [--points 10000]\n"
        "                          [--drop 0.75] [--methods articulated,no-global,rigid] [--residuals 0,25,100]\n"
        "                          [--json R.json] [tracker options] [stream options]\n\n"
        "Synthesizes depth-camera clouds of each clip (as synth-cloud), tracks them from the true first pose with\n"
        "each method (articulated: ARTICP; no-global: without the second-moment check; rigid: one rigid ICP of the\n"
        "whole body) and prints mean joint position error, the paper's normalised joint error and frames per\n"
        "second of tracking on one core. Then codes the articulated method's result as .wpcs streams at each\n"
        "--residuals level (default 0,25,100; empty: none) and prints bytes per frame, the ratio against raw\n"
        "points, D1/D2 PSNR, the PSNR of six rendered views and Draco's bytes at the same D1 (docs/capture.md).\n\n%s\n%s\n%s",
        kTrackerOptionsHelp, kStreamOptionsHelp, kImportOptionsHelp);
    return 0;
  }
  if (args.positional().empty()) throw UsageError("expected one or more CLIPS");
  const std::vector<double> noises = NumberList(args.value("noise").value_or("0,0.5,1"), "--noise");
  const int frames_wanted = static_cast<int>(args.number("frames", 90));
  const int first = static_cast<int>(args.number("first", 0));
  const double fps = args.number("fps", 30.0);
  capture::CloudSynthesisOptions synth;
  synth.points = static_cast<int>(args.number("points", synth.points));
  synth.drop = args.number("drop", synth.drop);
  synth.seed = static_cast<std::uint64_t>(args.number("seed", 1));
  if (frames_wanted < 2 || first < 0 || !(fps > 0) || synth.points < 100 || !(synth.drop >= 0 && synth.drop < 1))
    throw UsageError("bad --frames, --first, --fps, --points or --drop");
  std::vector<Method> methods;
  std::stringstream list(args.value("methods").value_or("articulated,no-global,rigid"));
  for (std::string name; std::getline(list, name, ',');) {
    Method m{name, TrackerOptionsFrom(args)};
    if (name == "no-global") m.options.global_fit = false;
    else if (name == "rigid") m.options.method = capture::TrackingMethod::kRigid;
    else if (name != "articulated") throw UsageError("--methods: unknown method '" + name + "'");
    methods.push_back(m);
  }
  nlohmann::ordered_json report = nlohmann::ordered_json::array();
  const std::vector<double> residual_levels = NumberList(args.value("residuals").value_or("0,25,100"), "--residuals");
  for (const double r : residual_levels)
    if (!(r >= 0 && r <= 400) || r != std::floor(r)) throw UsageError("--residuals: each level must be an integer percent in [0, 400]");
  std::vector<std::unique_ptr<capture::ArticulatedBody>> bodies;  // outlive the compression runs
  struct Compression {
    std::string clip;
    double noise;
    Clip motion;
    std::vector<capture::PointCloud> link_models, frames;
    const capture::ArticulatedBody* body;
  };
  std::vector<Compression> compression;
  std::printf("| clip | frames | noise cm | method | joint error cm | normalised | link joints cm | fps |\n|---|---|---|---|---|---|---|---|\n");
  for (const std::string& path : args.positional()) {
    const ImportedClip source = ImportClip(path, ImportOptionsFrom(args));
    const Clip all = capture::SubsampleClip(source.clip, fps);
    const int frames = std::min(frames_wanted, all.frame_count - first);
    if (frames < 2) throw UsageError(path + ": fewer than 2 frames after --first at --fps");
    const Clip truth = capture::ClipFrames(all, first, frames);
    const Skeleton& s = *truth.skeleton;
    bodies.push_back(std::make_unique<capture::ArticulatedBody>(capture::ArticulatedBody::FromSkeleton(s)));
    const capture::ArticulatedBody& body = *bodies.back();
    const auto cameras = capture::RingOfCamerasAround(truth, body.height(), synth.cameras, synth.camera_distance);
    std::vector<int> link_joints;  // the joints that carry a link: the error without fingers and toes
    for (const capture::BodyLink& link : body.links()) link_joints.push_back(link.joint);
    std::vector<TransformT<double>> first_pose(static_cast<std::size_t>(s.joint_count()));
    ClipFrameLocalPose<double>(truth, 0, first_pose);
    for (const double noise : noises) {
      capture::CloudSynthesisOptions o = synth;
      o.noise_cm = noise;
      std::vector<capture::PointCloud> clouds;
      std::vector<glm::dmat4> model(static_cast<std::size_t>(s.joint_count()));
      double radius = 0.0;
      for (int f = 0; f < frames; ++f) {
        ComputeModelMatrices(truth, f, model);
        clouds.push_back(capture::SynthesizeCloud(body, model, cameras, o, static_cast<std::uint64_t>(f)));
        radius += capture::BoundingBall(clouds.back().positions).radius;
      }
      radius /= frames;
      for (const Method& m : methods) {
        capture::TrackedSequence tracked = capture::TrackSequence(truth.skeleton, body, first_pose, clouds, truth.sample_rate, m.options);
        const double ms = tracked.milliseconds;
        const double error = capture::MeanJointError(truth, tracked.motion);
        const double link_error = capture::MeanJointError(truth, tracked.motion, link_joints);
        const double rate = ms > 0 ? 1000.0 * (frames - 1) / ms : 0.0;
        std::printf("| %s | %d | %.3g | %s | %.2f | %.4f | %.2f | %.0f |\n", std::filesystem::path(path).stem().string().c_str(), frames, noise,
                    m.name.c_str(), 100.0 * error, error / radius, 100.0 * link_error, rate);
        std::fflush(stdout);
        report.push_back({{"clip", path}, {"frames", frames}, {"points", clouds[1].size()}, {"noise_cm", noise}, {"method", m.name},
                          {"joint_error_cm", 100.0 * error}, {"normalised_joint_error", error / radius},
                          {"link_joint_error_cm", 100.0 * link_error}, {"fps", rate}});
        if (m.name == "articulated")
          compression.push_back(Compression{std::filesystem::path(path).stem().string(), noise, std::move(tracked.motion), std::move(tracked.link_models), clouds, &body});
      }
    }
  }
  // Compression of the tracked sequences (the articulated method's motion).
  nlohmann::ordered_json streams = nlohmann::ordered_json::array();
  if (!compression.empty() && !residual_levels.empty()) {
    std::printf("\n| clip | noise cm | residuals %% | bytes/frame | ratio | D1 dB | D2 dB | views dB | Draco bytes/frame at D1 | Draco / ours |\n"
                "|---|---|---|---|---|---|---|---|---|---|\n");
    for (const Compression& c : compression) {
      for (const double level : residual_levels) {
        capture::CloudStreamOptions options = StreamOptionsFrom(args);
        options.residual_percent = static_cast<int>(level);
        capture::CloudStreamReport sizes;
        const std::string bytes = capture::EncodeCloudStream(*c.body, c.link_models, c.motion, c.frames, options, &sizes);
        const capture::CloudStreamReader reader(bytes, c.clip + ".wpcs");
        double d1 = 0, d2 = 0, views = 0, draco_bytes = 0;
        int measured = 0, draco_frames = 0;
        for (int f = 0; f < reader.frame_count(); ++f) {
          const capture::PointCloud decoded = reader.DecodeFrame(f);
          const capture::GeometryPsnr psnr = capture::MeasureGeometryPsnr(c.frames[static_cast<std::size_t>(f)], decoded);
          d1 += psnr.d1_db, d2 += psnr.d2_db, ++measured;
          if (f % 5 == 0) {
            views += capture::RenderedViewPsnr(c.frames[static_cast<std::size_t>(f)], decoded);
            draco_bytes += static_cast<double>(DracoAtD1(c.frames[static_cast<std::size_t>(f)], psnr.d1_db).bytes);
            ++draco_frames;
          }
        }
        d1 /= measured, d2 /= measured, views /= draco_frames, draco_bytes /= draco_frames;
        const double per_frame = static_cast<double>(sizes.bytes) / reader.frame_count();
        std::printf("| %s | %.3g | %.0f | %.0f | %.0f:1 | %.1f | %.1f | %.1f | %.0f | %.1f |\n", c.clip.c_str(), c.noise, level, per_frame, sizes.ratio(), d1, d2,
                    views, draco_bytes, draco_bytes / per_frame);
        std::fflush(stdout);
        streams.push_back({{"clip", c.clip}, {"noise_cm", c.noise}, {"residual_percent", level}, {"bytes", sizes.bytes}, {"model_bytes", sizes.model_bytes},
                           {"motion_bytes", sizes.motion_bytes}, {"residual_depth_bytes", sizes.residual_depth_bytes},
                           {"residual_colour_bytes", sizes.residual_colour_bytes}, {"raw_bytes", sizes.raw_bytes}, {"ratio", sizes.ratio()},
                           {"d1_db", d1}, {"d2_db", d2}, {"view_psnr_db", views}, {"draco_bytes_per_frame", draco_bytes}});
      }
    }
  }
  if (const auto json = args.value("json"))
    WriteFileAtomically(*json, nlohmann::ordered_json{{"tracking", report}, {"compression", streams}}.dump(2) + "\n");
  return 0;
}

}  // namespace wavanim::cli
