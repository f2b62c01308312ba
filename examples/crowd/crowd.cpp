// wavanim-crowd: N characters, each playing two wavelet clips — legs and hips
// from one, the upper body overridden by the other — sampled, blended and
// converted to model space on every core, every frame. The characters move
// through the world by the first clip's root motion, and the second clip
// follows the first in step through their sync markers (a sync group), when
// the clips have them (the default clips do: docs/runtime.md#root-motion).
// Prints the per-frame cost. Runtime API only (plus the baker, when built
// with it, to generate the two default clips).
//
//   wavanim-crowd [--characters N] [--frames F] [--threads T] [--clips A.wclip,B.wclip]
//                 [--write-clips DIR] [--stream] [--quiet]
//
// --stream: the clips are streamed as an engine streams from disk
// (docs/runtime.md#streaming): the characters start on each clip's coarse
// part (its keys) while a loader thread brings the residual parts in a
// shuffled order, registering each as it lands.
#include <algorithm>
#include <cmath>
#include <barrier>
#include <cstring>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "wavanim/runtime/blending_job.h"
#include "wavanim/runtime/clip_events.h"
#include "wavanim/runtime/joint_mask.h"
#include "wavanim/runtime/local_to_model.h"
#include "wavanim/runtime/root_motion.h"
#include "wavanim/runtime/sampling_job.h"
#include "wavanim/runtime/wavelet_clip.h"

#ifdef WAVANIM_CROWD_CAN_BAKE
#include "wavanim/base/atomic_file.h"
#include "wavanim/bake/codec/annotated_bake.h"
#include "wavanim/bake/synthetic_walk.h"
#endif

namespace {

using namespace wavanim;

struct Options {
  int characters = 1000;
  int frames = 300;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string clips;
  std::string write_clips;
  bool stream = false;
  bool quiet = false;
};

[[noreturn]] void Usage(const char* why) {
  std::fprintf(stderr, "wavanim-crowd: %s\nusage: wavanim-crowd [--characters N] [--frames F] [--threads T] "
                       "[--clips A.wclip,B.wclip] [--write-clips DIR] [--stream] [--quiet]\n", why);
  std::exit(2);
}

Options Parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) Usage(("missing value after " + a).c_str());
      return argv[++i];
    };
    auto number = [&](int lo, int hi) {
      const std::string v = next();
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (*end != '\0' || n < lo || n > hi) Usage((a + " must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]").c_str());
      return static_cast<int>(n);
    };
    if (a == "--characters") o.characters = number(1, 1000000);
    else if (a == "--frames") o.frames = number(1, 1000000);
    else if (a == "--threads") o.threads = number(1, 256);
    else if (a == "--clips") o.clips = next();
    else if (a == "--write-clips") o.write_clips = next();
    else if (a == "--stream") o.stream = true;
    else if (a == "--quiet") o.quiet = true;
    else Usage(("unknown option " + a).c_str());
  }
  return o;
}

// The two clips' bytes: from files, or generated (a walk and a faster, longer-strided "run").
std::vector<std::string> ClipBytes(const Options& o) {
  std::vector<std::string> out;
  if (!o.clips.empty()) {
    const auto comma = o.clips.find(',');
    if (comma == std::string::npos) Usage("--clips takes two files separated by a comma");
    for (const std::string& path : {o.clips.substr(0, comma), o.clips.substr(comma + 1)}) {
      std::ifstream in(path, std::ios::binary);
      if (!in) {
        std::fprintf(stderr, "wavanim-crowd: %s: cannot open\n", path.c_str());
        std::exit(1);
      }
      out.emplace_back((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    }
    return out;
  }
#ifdef WAVANIM_CROWD_CAN_BAKE
  SyntheticWalkOptions walk;
  walk.frames = 480;
  SyntheticWalkOptions run = walk;
  run.speed = 3.0;
  run.stride_frequency = 1.4;
  run.turn_degrees_per_second = -35;
  BakeSettings settings;
  settings.value = 0.01;
  settings.selection = Selection::kStandard;  // quick to start; `wavanim bake` makes smaller assets
  for (const auto& w : {walk, run}) {
    // Root motion split off, and the gait cycle marked for the sync group:
    // the left foot at each cycle's start, the right half a cycle later (the
    // procedural walk plants no foot for `bake --foot-markers` to find).
    AnnotationOptions annotations;
    annotations.root_motion = RootMotionMode::kPlanar;
    const double duration = (w.frames - 1) / w.sample_rate;
    for (double t = 0.0; t <= duration; t += 1.0 / w.stride_frequency) {
      annotations.events.push_back({t, "foot_down_l", ClipEventKind::kSyncMarker});
      if (t + 0.5 / w.stride_frequency <= duration) annotations.events.push_back({t + 0.5 / w.stride_frequency, "foot_down_r", ClipEventKind::kSyncMarker});
    }
    out.push_back(BakeAnnotatedClip(MakeSyntheticWalk(w).clip, settings, annotations).result.bytes);
  }
  if (!o.write_clips.empty()) {
    WriteFileAtomically(o.write_clips + "/walk.wclip", out[0]);
    WriteFileAtomically(o.write_clips + "/run.wclip", out[1]);
  }
  return out;
#else
  Usage("this build has no baker: pass --clips A.wclip,B.wclip");
#endif
}

// A clip streamed into a buffer of its file's size: the coarse part now,
// the rest part by part (Stream).
struct StreamedClip {
  struct alignas(16) Block { std::byte bytes[16]; };
  std::vector<Block> storage;
  WaveletClip clip;
  std::byte* data() { return reinterpret_cast<std::byte*>(storage.data()); }

  std::string Begin(const std::string& file) {
    storage.assign((file.size() + 15) / 16, Block{});
    std::size_t have = std::min<std::size_t>(file.size(), 256);
    for (std::size_t want; (want = WaveletClip::StreamingCoarseBytes({reinterpret_cast<const std::byte*>(file.data()), have})) > have;)
      have = std::min(want, file.size());
    if (have == 0 || WaveletClip::StreamingCoarseBytes({reinterpret_cast<const std::byte*>(file.data()), have}) == 0)
      return "not a resident clip (bake it with the default --coding resident)";
    std::memcpy(data(), file.data(), have);
    return WaveletClip::LoadStreaming({data(), file.size()}, &clip);
  }
  // Copies part p into place and registers it.
  std::string Arrive(const std::string& file, int part) {
    const auto [begin, end] = clip.StreamingPartRange(part);
    std::memcpy(data() + begin, file.data() + begin, end - begin);
    return clip.RegisterStreamingPart(part);
  }
};

struct Character {
  float time[2] = {0, 0};
  float speed[2] = {1, 1};
  Transform world;  // where root motion has taken the character
  SamplingContext context[2];
  SamplingContext root_context;  // for clip 0's root-motion track
  std::vector<Transform> sampled[2];
  std::vector<Transform> blended;
  std::vector<glm::mat4> model;
};

}  // namespace

int main(int argc, char** argv) {
  const Options o = Parse(argc, argv);
  const std::vector<std::string> bytes = ClipBytes(o);
  WaveletClipFile files[2];
  for (int c = 0; c < 2; ++c) {
    if (std::string e = files[c].Assign({reinterpret_cast<const std::byte*>(bytes[c].data()), bytes[c].size()}, "clip " + std::to_string(c)); !e.empty()) {
      std::fprintf(stderr, "wavanim-crowd: %s\n", e.c_str());
      return 1;
    }
    // A game holds the resident form (a range-coded file with 0 levels becomes it on load).
    if (!files[c].clip().resident()) {
      std::fprintf(stderr, "wavanim-crowd: clip %d is in the packed form (coefficient planes, %d wavelet levels), not resident: bake it with the default --coding resident\n",
                   c, files[c].clip().levels());
      return 1;
    }
  }
  // Streaming: the characters sample the streamed clips; the whole file of
  // clip 0 is kept for its skeleton section (tools' data, not streamed).
  StreamedClip streamed[2];
  const WaveletClip* clips[2] = {&files[0].clip(), &files[1].clip()};
  if (o.stream)
    for (int c = 0; c < 2; ++c) {
      if (std::string e = streamed[c].Begin(bytes[c]); !e.empty()) {
        std::fprintf(stderr, "wavanim-crowd: clip %d: %s\n", c, e.c_str());
        return 1;
      }
      clips[c] = &streamed[c].clip;
    }
  Skeleton skeleton;
  if (std::string e = ReadEmbeddedSkeleton(files[0].clip(), &skeleton); !e.empty()) {
    std::fprintf(stderr, "wavanim-crowd: clip 0: %s\n", e.c_str());
    return 1;
  }
  // One base pose per clip on this skeleton (it also checks that the clip
  // fits the skeleton), shared by every character.
  ClipBasePose base_poses[2];
  for (int c = 0; c < 2; ++c) {
    if (std::string e = base_poses[c].Build(*clips[c], skeleton); !e.empty()) {
      std::fprintf(stderr, "wavanim-crowd: clip %d: %s\n", c, e.c_str());
      return 1;
    }
  }
  const int n = skeleton.joint_count();
  // Upper body (Spine and below it) from clip 1, everything else from clip 0.
  std::vector<float> upper(n, 0.0f), lower(n, 1.0f);
  const char* spine = skeleton.FindJoint("Spine") >= 0 ? "Spine" : skeleton.joints[std::min(1, n - 1)].name.c_str();
  SetSubtreeWeight(skeleton, spine, 1.0f, upper);
  SetSubtreeWeight(skeleton, spine, 0.0f, lower);
  std::vector<std::uint8_t> mask[2] = {std::vector<std::uint8_t>(n), std::vector<std::uint8_t>(n)};
  const std::span<const float> lower_set[] = {lower}, upper_set[] = {upper};
  SamplingMaskFromWeights(lower_set, mask[0]);
  SamplingMaskFromWeights(upper_set, mask[1]);
  std::vector<Transform> rest(n);
  RestPose(skeleton, rest);
  // Root motion from clip 0 (the legs' clip), when it has a track; clip 1 in
  // step with clip 0 when both have sync markers.
  RootMotionTrack track;
  const bool root_motion = track.Bind(*clips[0]).empty();
  const bool synced = clips[0]->duration() > 0.0f && clips[1]->duration() > 0.0f && SyncPositionAt(*clips[0], 0.0f).marker >= 0 &&
                      SyncPositionAt(*clips[1], 0.0f).marker >= 0;

  std::vector<Character> crowd(o.characters);
  std::uint32_t seed = 12345;
  auto random = [&seed]() { return (seed = seed * 1664525u + 1013904223u) / 4294967296.0f; };
  for (Character& ch : crowd) {
    for (int c = 0; c < 2; ++c) {
      ch.context[c].Reserve(*clips[c]);
      ch.sampled[c].assign(n, Transform{});
      ch.time[c] = random() * clips[c]->duration();
      ch.speed[c] = 0.8f + 0.4f * random();
    }
    ch.blended.assign(n, Transform{});
    ch.model.assign(n, glm::mat4(1.0f));
    ch.world.translation = {40.0f * (random() - 0.5f), 0.0f, 40.0f * (random() - 0.5f)};
    ch.world.rotation = glm::angleAxis(6.2831853f * random(), glm::vec3(0.0f, 1.0f, 0.0f));
    if (root_motion) ch.root_context.Reserve(track.clip());
  }

  const float dt = 1.0f / 60.0f;
  const int threads = std::min(o.threads, o.characters);
  std::vector<double> frame_us(o.frames);
  std::chrono::steady_clock::time_point frame_start;
  int frame = 0;
  std::barrier sync(threads, [&]() noexcept {
    // Runs once per phase, between frames: time the frame that just finished, start the next.
    const auto now = std::chrono::steady_clock::now();
    if (frame > 0) frame_us[frame - 1] = std::chrono::duration<double, std::micro>(now - frame_start).count();
    frame_start = now;
    ++frame;
  });
  auto worker = [&](int t) {
    const std::size_t begin = crowd.size() * t / threads, end = crowd.size() * (t + 1) / threads;
    BlendLayer base, overlay;
    SamplingJob sample;
    sample.skeleton = &skeleton;
    sample.loop = true;
    BlendingJob blend;
    blend.rest_pose = rest;
    RootMotionJob move;
    move.track = &track;
    move.loop = true;
    sync.arrive_and_wait();  // start together
    for (int f = 0; f < o.frames; ++f) {
      for (std::size_t i = begin; i < end; ++i) {
        Character& ch = crowd[i];
        const float before = ch.time[0];
        ch.time[0] += dt * ch.speed[0];
        if (synced) ch.time[1] = SyncedTime(*clips[0], std::fmod(ch.time[0], clips[0]->duration()), *clips[1], ch.time[1]);
        else ch.time[1] += dt * ch.speed[1];
        if (root_motion) {
          Transform delta;
          move.from = before;
          move.to = ch.time[0];
          move.context = &ch.root_context;
          move.output = &delta;
          move.Run();
          ch.world = Compose(ch.world, delta);
        }
        for (int c = 0; c < 2; ++c) {
          sample.clip = clips[c];
          sample.base_pose = &base_poses[c];
          sample.time = ch.time[c];
          sample.joint_mask = mask[c];
          sample.context = &ch.context[c];
          sample.output = ch.sampled[c];
          sample.Run();
        }
        base = {ch.sampled[0], 1.0f, lower};
        overlay = {ch.sampled[1], 1.0f, upper};
        blend.layers = {&base, 1};
        blend.override_layers = {&overlay, 1};
        blend.output = ch.blended;
        blend.Run();
        ch.blended[0] = Compose(ch.world, ch.blended[0]);  // the in-place pose where the character is
        LocalToModel<float>(skeleton, ch.blended, ch.model);
      }
      sync.arrive_and_wait();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker, t);
  // The loader: every part of both clips in a shuffled order, while the characters play.
  std::string stream_error;
  std::thread loader;
  if (o.stream)
    loader = std::thread([&] {
      std::vector<std::pair<int, int>> parts;
      for (int c = 0; c < 2; ++c)
        for (int p = 0; p < streamed[c].clip.streaming_part_count(); ++p) parts.emplace_back(c, p);
      std::uint32_t state = 777;
      for (std::size_t i = parts.size(); i > 1; --i) std::swap(parts[i - 1], parts[(state = state * 1664525u + 1013904223u) % i]);
      for (const auto& [c, p] : parts) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
        if (std::string e = streamed[c].Arrive(bytes[c], p); !e.empty() && stream_error.empty()) stream_error = e;
      }
    });
  worker(0);
  for (auto& th : pool) th.join();
  if (loader.joinable()) loader.join();
  if (!stream_error.empty()) {
    std::fprintf(stderr, "wavanim-crowd: streaming: %s\n", stream_error.c_str());
    return 1;
  }

  std::vector<double> sorted = frame_us;
  std::sort(sorted.begin(), sorted.end());
  double sum = 0;
  for (const double v : frame_us) sum += v;
  const double mean = sum / o.frames;
  // A checksum of the final poses, so the work cannot be optimised away and runs can be compared.
  double check = 0;
  for (const Character& ch : crowd) check += ch.model[n - 1][3][0] + ch.model[n - 1][3][2];
  if (!o.quiet) {
    std::printf("%d characters x %d frames on %d threads, %d joints, clips %zu + %zu bytes\n", o.characters, o.frames, threads, n,
                files[0].clip().size_bytes(), files[1].clip().size_bytes());
    std::printf("per frame: mean %.1f us, median %.1f us, p99 %.1f us; per character: %.3f us (%.3f us x %d threads)\n", mean,
                sorted[sorted.size() / 2], sorted[std::min(sorted.size() - 1, sorted.size() * 99 / 100)], mean / o.characters,
                mean * threads / o.characters, threads);
    std::printf("context memory per character: %zu bytes (2 clip slots%s)\n",
                crowd[0].context[0].size_bytes() + crowd[0].context[1].size_bytes() + crowd[0].root_context.size_bytes(),
                root_motion ? " and the root-motion track" : "");
    std::printf("root motion: %s; sync group: %s\n", root_motion ? "clip 0's track moves each character" : "none (clip 0 has no track)",
                synced ? "clip 1 follows clip 0's sync markers" : "none (a clip has no sync markers)");
  }
  std::printf("%d frames done, checksum %.6f\n", o.frames, check);
  return 0;
}
