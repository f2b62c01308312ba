// The default job: needs no data files. Generates a synthetic walk, prints its
// summary, exports it to BVH and glTF and re-imports both (round-trip errors),
// bakes it into a wavelet clip at two error targets (ratio, errors, bake
// time), then plays the asset on many characters with the runtime (two
// samples + an upper/lower-body blend + local-to-model per character) and
// prints the cost per character.
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "arguments.h"
#include "commands.h"
#include "wavanim/base/atomic_file.h"
#include "wavanim/bake/clip_summary.h"
#include "wavanim/bake/codec/wavelet_clip_encoder.h"
#include "wavanim/runtime/blending_job.h"
#include "wavanim/runtime/joint_mask.h"
#include "wavanim/runtime/local_to_model.h"
#include "wavanim/runtime/sampling_job.h"
#include "wavanim/bake/export/export.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/bake/metrics.h"
#include "wavanim/bake/synthetic_walk.h"

namespace wavanim::cli {

namespace {
double Milliseconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}
}  // namespace

int Demo(const std::vector<std::string>& argv) {
  const Arguments args(argv, {"output-dir", "frames", "characters"}, {"export-only"});
  if (args.help()) {
    std::printf("usage: wavanim demo [--output-dir DIR] [--frames N] [--characters C]\n\n"
                "Generates a procedural walk (31-joint CMU-like skeleton, 120 Hz, default 1200 frames), prints\n"
                "its summary, writes DIR/walk.bvh and DIR/walk.glb (default DIR: wavanim-demo), re-imports both\n"
                "and prints the round-trip errors (cm) and timings; bakes DIR/walk.wclip (max virtual-vertex error\n"
                "0.01 cm) and DIR/walk-ep05.wclip (e_p 0.5 cm, foot IK) and prints ratio, errors and bake time;\n"
                "then plays walk.wclip on C characters (default 1000) for 120 frames on one core and prints the\n"
                "cost per character. --export-only stops after the BVH and glTF files (tools use it for test data).\n");
    return 0;
  }
  const std::string dir = args.value("output-dir").value_or("wavanim-demo");
  const double frames = args.number("frames", 1200);
  if (frames < 1 || frames > 1e7) throw UsageError("--frames must be between 1 and 10^7");
  std::filesystem::create_directories(dir);

  SyntheticWalkOptions walk;
  walk.frames = static_cast<int>(frames);
  auto t0 = std::chrono::steady_clock::now();
  const ImportedClip clip = MakeSyntheticWalk(walk);
  std::printf("generated %d frames in %.2f ms\n%s\n", clip.clip.frame_count, Milliseconds(t0),
              ClipSummaryJson(clip).c_str());

  std::printf("\n%-10s %10s %10s %10s %14s %12s %12s\n", "format", "bytes", "export ms", "import ms", "e_p (cm)",
              "max joint", "max vv (cm)");
  for (const char* name : {"walk.bvh", "walk.glb"}) {
    const std::string path = (std::filesystem::path(dir) / name).string();
    t0 = std::chrono::steady_clock::now();
    ExportClip(clip, path);
    const double export_ms = Milliseconds(t0);
    t0 = std::chrono::steady_clock::now();
    const ImportedClip back = ImportClip(path);
    const double import_ms = Milliseconds(t0);
    const ErrorReport r = MeasureError(clip.clip, back.clip);
    std::printf("%-10s %10ju %10.2f %10.2f %14.3g %12.3g %12.3g\n", name, static_cast<std::uintmax_t>(std::filesystem::file_size(path)),
                export_ms, import_ms, r.positional_distortion_cm, r.max_joint_error_cm, r.max_virtual_vertex_error_cm);
  }
  std::printf("\nwrote %s/walk.bvh and %s/walk.glb\n", dir.c_str(), dir.c_str());
  if (args.flag("export-only")) return 0;

  // Bake.
  std::printf("\n%-16s %10s %10s %8s %10s %10s %10s %12s %10s\n", "asset", "raw bytes", "bytes", "ratio", "e_p (cm)", "max joint",
              "max vv", "footskate", "bake ms");
  std::string played;
  for (const bool precise : {true, false}) {
    BakeSettings settings;
    if (precise) {
      settings.value = 0.01;
    } else {
      settings.target = BakeTarget::kPositionalDistortion;
      settings.value = 0.5;
      settings.foot_joints = DetectFeet(*clip.clip.skeleton);
    }
    const BakeResult r = BakeWaveletClip(clip.clip, settings);
    const char* name = precise ? "walk.wclip" : "walk-ep05.wclip";
    WriteFileAtomically((std::filesystem::path(dir) / name).string(), r.bytes);
    char footskate[32] = "no contacts";  // the synthetic walk slides its feet: no contact frames
    if (r.foot_contact.contact_frames > 0) std::snprintf(footskate, sizeof footskate, "%.4f", r.foot_contact.mean_error_cm);
    std::printf("%-16s %10.0f %10zu %8.1f %10.4f %10.4f %10.4f %12s %10.0f\n", name, RawClipBytes(clip.clip), r.bytes.size(),
                RawClipBytes(clip.clip) / r.bytes.size(), r.error.positional_distortion_cm, r.error.max_joint_error_cm,
                r.error.max_virtual_vertex_error_cm, footskate, r.bake_ms);
    if (precise) played = r.bytes;
  }

  // Play on many characters (one core): legs from one time, upper body from another.
  const double characters = args.number("characters", 1000);
  if (characters < 1 || characters > 1e6) throw UsageError("--characters must be between 1 and 10^6");
  WaveletClipFile file;
  if (std::string e = file.Assign({reinterpret_cast<const std::byte*>(played.data()), played.size()}, "walk.wclip"); !e.empty()) throw Error(e);
  const Skeleton& skeleton = *clip.clip.skeleton;
  const int n = skeleton.joint_count(), count = static_cast<int>(characters);
  std::vector<float> upper(n, 0.0f), lower(n, 1.0f);
  SetSubtreeWeight(skeleton, "Spine", 1.0f, upper);
  SetSubtreeWeight(skeleton, "Spine", 0.0f, lower);
  std::vector<std::uint8_t> upper_mask(n), lower_mask(n);
  for (int j = 0; j < n; ++j) upper_mask[j] = upper[j] > 0, lower_mask[j] = lower[j] > 0;
  std::vector<Transform> rest(n), a(n), b(n), blended(n);
  RestPose(skeleton, rest);
  std::vector<glm::mat4> model(n);
  std::vector<SamplingContext> contexts(2 * count, SamplingContext(file.clip()));
  ClipBasePose base_pose;
  if (std::string e = base_pose.Build(file.clip(), skeleton); !e.empty()) throw Error(e);
  SamplingJob sample;
  sample.clip = &file.clip();
  sample.skeleton = &skeleton;
  sample.base_pose = &base_pose;
  sample.loop = true;
  const BlendLayer base{a, 1.0f, lower}, overlay{b, 1.0f, upper};
  BlendingJob blend;
  blend.layers = {&base, 1};
  blend.override_layers = {&overlay, 1};
  blend.rest_pose = rest;
  blend.output = blended;
  const int play_frames = 120;
  double check = 0;
  t0 = std::chrono::steady_clock::now();
  for (int f = 0; f < play_frames; ++f) {
    for (int c = 0; c < count; ++c) {
      const float t = f / 60.0f + 0.37f * static_cast<float>(c);
      sample.time = t, sample.joint_mask = lower_mask, sample.context = &contexts[2 * c], sample.output = a;
      sample.Run();
      sample.time = 0.8f * t, sample.joint_mask = upper_mask, sample.context = &contexts[2 * c + 1], sample.output = b;
      sample.Run();
      blend.Run();
      LocalToModel<float>(skeleton, blended, model);
      check += model[n - 1][3][1];
    }
  }
  const double play_ms = Milliseconds(t0);
  std::printf("\nplayed walk.wclip on %d characters x %d frames (2 samples + blend + local-to-model each): %.3f us per character"
              " per frame, %.2f ms per frame (one core; checksum %.3f)\n",
              count, play_frames, 1000.0 * play_ms / (static_cast<double>(count) * play_frames), play_ms / play_frames, check);
  return 0;
}

}  // namespace wavanim::cli
