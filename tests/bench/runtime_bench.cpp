// Runtime microbenchmarks (issue: per-character decode cost). Every benchmark
// reports items = characters (or poses), so items_per_second reads per character.
//
// Clips: the ACL CMU clips (44 bones, 24 Hz) and CMU BVH clips (31 joints,
// 120 Hz) from --data DIR (default ../shared/data when present), else the
// built-in generated walks at 30 and 120 Hz. Each clip is baked at 0.01 cm
// max virtual-vertex error. The baseline, BM_RawSamplePose, samples the same
// clip stored as raw float keys (two-key lerp + Euler -> quaternion).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <memory>
#include <random>

#include "clip_flush.h"
#include "runtime_bench.h"
#include "wavanim/bake/codec/wavelet_clip_encoder.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/bake/synthetic_walk.h"
#include "wavanim/runtime/aim_ik_job.h"
#include "wavanim/runtime/blending_job.h"
#include "wavanim/runtime/joint_mask.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/local_to_model.h"
#include "wavanim/runtime/sampling_job.h"
#include "wavanim/runtime/two_bone_ik.h"

namespace wavanim::bench {

namespace {

std::string g_data_dir;

struct BakedClip {
  std::string name;
  std::size_t file_bytes = 0;  // the baked file, as it ships
  ImportedClip source;
  std::unique_ptr<WaveletClipFile> file;
  std::unique_ptr<ClipBasePose> base;  // shared by every sampler of the clip, as a game would
};

std::vector<BakedClip>& Clips() {
  static std::vector<BakedClip> clips;
  return clips;
}

// Each clip twice, in the same run: the resident form (the default bake,
// sampled where it lies) and, as the baseline, the coefficient planes a
// range-coded bake (the level race) expands to on load (name + "-planes").
void AddClip(const std::string& name, const ImportedClip& clip) {
  for (const ClipCoding coding : {ClipCoding::kResident, ClipCoding::kRange}) {
    BakeSettings settings;
    settings.value = 0.01;
    settings.coding = coding;
    if (!clip.source.acl_vertex_distance_cm.empty()) settings.per_joint_shell_cm = clip.source.acl_vertex_distance_cm;
    const BakeResult r = BakeWaveletClip(clip.clip, settings);
    auto file = std::make_unique<WaveletClipFile>();
    if (std::string e = file->Assign({reinterpret_cast<const std::byte*>(r.bytes.data()), r.bytes.size()}, name, WaveletClipFile::Expansion::kPacked); !e.empty())
      std::abort();
    auto base = std::make_unique<ClipBasePose>();
    if (!base->Build(file->clip(), *clip.clip.skeleton).empty()) std::abort();
    Clips().push_back({coding == ClipCoding::kResident ? name : name + "-planes", r.bytes.size(), clip, std::move(file), std::move(base)});
  }
}

void LoadClips() {
  std::string dir = g_data_dir;
  if (dir.empty() && std::filesystem::is_directory("../shared/data")) dir = "../shared/data";
  if (!dir.empty()) {
    for (const char* name : {"acl-cmu/104_30.acl.sjson", "acl-cmu/27_06.acl.sjson", "cmu/mb2010/01_01.bvh"}) {
      const std::string path = (std::filesystem::path(dir) / name).string();
      if (std::filesystem::exists(path)) AddClip(std::filesystem::path(name).stem().string(), ImportClip(path));
    }
  }
  if (Clips().empty()) {
    for (const double rate : {30.0, 120.0}) {
      SyntheticWalkOptions o;
      o.sample_rate = rate;
      o.frames = static_cast<int>(rate * 10);
      AddClip("walk" + std::to_string(static_cast<int>(rate)) + "hz", MakeSyntheticWalk(o));
    }
  }
}

// 100 evenly spaced times over the clip (the ACL benchmark's protocol).
std::vector<float> EvenTimes(const WaveletClip& clip, int count) {
  std::vector<float> t(count);
  for (int i = 0; i < count; ++i) t[i] = clip.duration() * i / (count - 1);
  return t;
}

struct Sampler {
  const BakedClip& clip;
  SamplingContext context;
  std::vector<Transform> out;
  SamplingJob job;
  explicit Sampler(const BakedClip& c)
      : clip(c), context(c.file->clip()),
        out(c.source.clip.skeleton->joint_count()) {
    job.clip = &c.file->clip();
    job.skeleton = c.source.clip.skeleton.get();
    job.base_pose = c.base.get();
    job.context = &context;
    job.output = out;
  }
};

// Forward playback at 60 Hz game time.
void SamplePose(benchmark::State& state, const BakedClip* clip) {
  Sampler s(*clip);
  const float dt = 1.0f / 60.0f, duration = clip->file->clip().duration();
  float t = 0;
  for (auto _ : state) {
    s.job.time = t;
    s.job.Run();
    benchmark::DoNotOptimize(s.out.data());
    t += dt;
    if (t > duration) t = 0;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["bytes"] = static_cast<double>(clip->file->clip().size_bytes());
  state.counters["file_bytes"] = static_cast<double>(clip->file_bytes);
  state.counters["base_pose_bytes"] = static_cast<double>(clip->base->size_bytes());
}

// Random seeks, cache flushed between calls is not simulated: random times defeat the cursor cache.
void SamplePoseRandom(benchmark::State& state, const BakedClip* clip) {
  Sampler s(*clip);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> uniform(0.0f, clip->file->clip().duration());
  std::vector<float> times(1024);
  for (float& t : times) t = uniform(rng);
  std::size_t i = 0;
  for (auto _ : state) {
    s.job.time = times[i++ & 1023];
    s.job.Run();
    benchmark::DoNotOptimize(s.out.data());
  }
  state.SetItemsProcessed(state.iterations());
}

// Cold: the 100 evenly spaced times, each after evicting the caches and
// dropping the context's cached frames (a cold seek). Only the Run() is timed,
// by the wall clock around it (manual time): PauseTiming / ResumeTiming read
// the thread CPU clock, a system call on a VM, and added ~2 us per call here
// (google/benchmark#179) — more than the decode. kSweep
// evicts everything (a 32 MiB sweep: code, skeleton, context and clip);
// kFlushClip flushes only the clip's bytes (and its base pose) with clflush, the protocol of ACL's
// decompression benchmark (the compressed data is cold, the decoder is not).
enum class Eviction { kSweep, kFlushClip };

// The clip's base pose is per-clip data too (ACL's clips hold their constant
// tracks): flushed with the clip.
void EvictClip(const WaveletClip& clip, const ClipBasePose& base, std::vector<char>& sweep) {
  if (kCanFlushLines) FlushClip(clip, base);
  else
    for (std::size_t k = 0; k < sweep.size(); k += 64) sweep[k] = static_cast<char>(sweep[k] + 1);
}

void SamplePoseCold(benchmark::State& state, const BakedClip* clip, Eviction eviction) {
  Sampler s(*clip);
  const std::vector<float> times = EvenTimes(clip->file->clip(), 100);
  std::vector<char> sweep(32 << 20);
  s.job.time = times[0];
  s.job.Run();  // binds the clip to the context (lane selection)
  std::vector<double> ns;  // per call, for the median (ACL reports the median)
  ns.reserve(static_cast<std::size_t>(state.max_iterations));
  std::size_t i = 0;
  for (auto _ : state) {
    if (eviction == Eviction::kSweep) {
      for (std::size_t k = 0; k < sweep.size(); k += 64) sweep[k] = static_cast<char>(sweep[k] + 1);
    } else {
      EvictClip(clip->file->clip(), *clip->base, sweep);
    }
    benchmark::ClobberMemory();
    s.context.Invalidate();
    s.job.time = times[i++ % times.size()];
    const auto start = std::chrono::steady_clock::now();
    s.job.Run();
    benchmark::DoNotOptimize(s.out.data());
    benchmark::ClobberMemory();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    state.SetIterationTime(seconds);
    ns.push_back(seconds * 1e9);
  }
  state.SetItemsProcessed(state.iterations());
  std::nth_element(ns.begin(), ns.begin() + ns.size() / 2, ns.end());
  state.counters["median_ns"] = ns.empty() ? 0.0 : ns[ns.size() / 2];
}

void SampleMasked(benchmark::State& state, const BakedClip* clip) {
  Sampler s(*clip);
  const Skeleton& sk = *clip->source.clip.skeleton;
  std::vector<std::uint8_t> mask(sk.joint_count(), 0);
  // The left leg only (or, on other skeletons, the second joint's subtree).
  int leg = -1;
  for (const char* name : {"LeftUpLeg", "lfemur", "lThigh"})
    if (leg < 0) leg = sk.FindJoint(name);
  if (leg < 0) leg = std::min(1, sk.joint_count() - 1);
  for (int j = 0; j < sk.joint_count(); ++j) mask[j] = IsInSubtree(sk, j, leg) ? 1 : 0;
  s.job.joint_mask = mask;
  const float dt = 1.0f / 60.0f, duration = clip->file->clip().duration();
  float t = 0;
  for (auto _ : state) {
    s.job.time = t;
    s.job.Run();
    benchmark::DoNotOptimize(s.out.data());
    t += dt;
    if (t > duration) t = 0;
  }
  state.SetItemsProcessed(state.iterations());
}

struct Character {
  Sampler a, b;
  std::vector<Transform> blended;
  std::vector<glm::mat4> model;
  float t0, t1;
  explicit Character(const BakedClip& clip, float phase) : a(clip), b(clip), blended(a.out.size()), model(a.out.size()), t0(phase), t1(phase * 0.5f) {}
};

struct UpperLower {
  std::vector<float> upper, lower;
  std::vector<std::uint8_t> upper_mask, lower_mask;
  std::vector<Transform> rest;
  explicit UpperLower(const Skeleton& sk) : upper(sk.joint_count(), 0.0f), lower(sk.joint_count(), 1.0f),
        upper_mask(sk.joint_count()), lower_mask(sk.joint_count()), rest(sk.joint_count()) {
    int spine = -1;
    for (const char* name : {"Spine", "lowerback", "abdomenLower"})
      if (spine < 0) spine = sk.FindJoint(name);
    if (spine < 0) spine = std::min(1, sk.joint_count() - 1);
    for (int j = 0; j < sk.joint_count(); ++j) {
      const bool up = IsInSubtree(sk, j, spine);
      upper[j] = up ? 1.0f : 0.0f;
      lower[j] = up ? 0.0f : 1.0f;
      upper_mask[j] = up;
      lower_mask[j] = !up;
    }
    RestPose(sk, rest);
  }
};

// One character's frame: two masked samples + upper/lower blend + local -> model.
void RunCharacter(Character& c, const UpperLower& m, const Skeleton& sk, float dt, float duration) {
  c.t0 += dt;
  c.t1 += dt * 1.1f;
  if (c.t0 > duration) c.t0 -= duration;
  if (c.t1 > duration) c.t1 -= duration;
  c.a.job.time = c.t0;
  c.a.job.joint_mask = m.lower_mask;
  c.a.job.Run();
  c.b.job.time = c.t1;
  c.b.job.joint_mask = m.upper_mask;
  c.b.job.Run();
  const BlendLayer base{c.a.out, 1.0f, m.lower}, overlay{c.b.out, 1.0f, m.upper};
  BlendingJob blend;
  blend.layers = {&base, 1};
  blend.override_layers = {&overlay, 1};
  blend.rest_pose = m.rest;
  blend.output = c.blended;
  blend.Run();
  LocalToModel<float>(sk, c.blended, c.model);
}

void Blend2Masked(benchmark::State& state, const BakedClip* clip) {
  const Skeleton& sk = *clip->source.clip.skeleton;
  Character c(*clip, 0.3f);
  const UpperLower m(sk);
  c.a.job.time = 0.2f, c.a.job.Run();
  c.b.job.time = 0.7f, c.b.job.Run();
  const BlendLayer base{c.a.out, 1.0f, m.lower}, overlay{c.b.out, 1.0f, m.upper};
  BlendingJob blend;
  blend.layers = {&base, 1};
  blend.override_layers = {&overlay, 1};
  blend.rest_pose = m.rest;
  blend.output = c.blended;
  for (auto _ : state) {
    blend.Run();
    benchmark::DoNotOptimize(c.blended.data());
  }
  state.SetItemsProcessed(state.iterations());
}

// The first joint named one of `names` (CMU's and ACL's spellings), or -1.
int JointNamed(const Skeleton& sk, std::initializer_list<const char*> names) {
  for (const char* name : names)
    if (const int j = sk.FindJoint(name); j >= 0) return j;
  return -1;
}

// Aim IK of the head, its parent and grandparent at a target that moves each
// call, from the pose the last call left (the clip's pose at 0.5 s first).
void AimIkBench(benchmark::State& state, const BakedClip* clip) {
  const Skeleton& sk = *clip->source.clip.skeleton;
  const int head = JointNamed(sk, {"Head", "head"});
  if (head < 0 || sk.joints[head].parent < 0 || sk.joints[sk.joints[head].parent].parent < 0) {
    state.SkipWithError("no head with two ancestors");
    return;
  }
  const int chain[] = {head, sk.joints[head].parent, sk.joints[sk.joints[head].parent].parent};
  const float weights[] = {0.5f, 0.5f, 1.0f};
  Sampler s(*clip);
  s.job.time = 0.5f;
  s.job.Run();
  std::vector<Transform> local = s.out;
  std::vector<glm::mat4> model(sk.joint_count());
  LocalToModel<float>(sk, local, model);
  const glm::vec3 ahead = Position(model[head]);
  AimIkJob job;
  job.skeleton = &sk;
  job.chain = chain;
  job.weights = weights;
  job.local = local;
  job.model = model;
  float t = 0;
  for (auto _ : state) {
    job.target = ahead + glm::vec3(std::sin(t), 0.2f * std::cos(3 * t), 1.0f) * 2.0f;
    t += 0.01f;
    job.Run();
    benchmark::DoNotOptimize(model.data());
  }
  state.SetItemsProcessed(state.iterations());
}

// TwoBoneIk of a foot's hip and knee, the baseline beside AimIkBench.
void TwoBoneIkBench(benchmark::State& state, const BakedClip* clip) {
  const Skeleton& sk = *clip->source.clip.skeleton;
  const int foot = JointNamed(sk, {"LeftFoot", "lFoot"});
  if (foot < 0 || sk.joints[foot].parent < 0 || sk.joints[sk.joints[foot].parent].parent < 0) {
    state.SkipWithError("no foot with a knee and hip");
    return;
  }
  const int knee = sk.joints[foot].parent, hip = sk.joints[knee].parent;
  Sampler s(*clip);
  s.job.time = 0.5f;
  s.job.Run();
  std::vector<glm::mat4> model(sk.joint_count());
  LocalToModel<float>(sk, s.out, model);
  Transform parent;
  const glm::mat4& pm = sk.joints[hip].parent >= 0 ? model[sk.joints[hip].parent] : glm::mat4(1.0f);
  parent.translation = Position(pm);
  parent.rotation = glm::normalize(glm::quat_cast(glm::mat3(pm)));
  const glm::vec3 foot_position = Position(model[foot]);
  float t = 0;
  for (auto _ : state) {
    Transform h = s.out[hip], k = s.out[knee];
    TwoBoneIk<float>(parent, &h, &k, s.out[foot], foot_position + glm::vec3(0.05f * std::sin(t), 0.05f, 0.0f));
    t += 0.01f;
    benchmark::DoNotOptimize(h);
    benchmark::DoNotOptimize(k);
  }
  state.SetItemsProcessed(state.iterations());
}

void LocalToModelBench(benchmark::State& state, const BakedClip* clip) {
  const Skeleton& sk = *clip->source.clip.skeleton;
  Sampler s(*clip);
  s.job.time = 0.5f;
  s.job.Run();
  std::vector<glm::mat4> model(sk.joint_count());
  for (auto _ : state) {
    LocalToModel<float>(sk, s.out, model);
    benchmark::DoNotOptimize(model.data());
  }
  state.SetItemsProcessed(state.iterations());
}

void Pipeline(benchmark::State& state, const BakedClip* clip) {
  const Skeleton& sk = *clip->source.clip.skeleton;
  const int count = static_cast<int>(state.range(0));
  std::vector<std::unique_ptr<Character>> crowd;
  for (int i = 0; i < count; ++i) crowd.push_back(std::make_unique<Character>(*clip, 0.37f * i));
  const UpperLower m(sk);
  const float duration = clip->file->clip().duration();
  for (auto _ : state) {
    for (auto& c : crowd) RunCharacter(*c, m, sk, 1.0f / 60.0f, duration);
    benchmark::DoNotOptimize(crowd.back()->model.data());
  }
  state.SetItemsProcessed(state.iterations() * count);
  state.counters["context_bytes"] = static_cast<double>(crowd[0]->a.context.size_bytes());
}

// Baseline: the clip as raw float keys, two-key lerp + per-joint Euler -> quaternion.
void RawSamplePose(benchmark::State& state, const BakedClip* clip) {
  const Clip& raw = clip->source.clip;
  std::vector<Transform> out(raw.skeleton->joint_count());
  std::vector<float> values(raw.channel_count());
  const float dt = 1.0f / 60.0f, duration = static_cast<float>(raw.duration());
  float t = 0;
  for (auto _ : state) {
    const double u = std::clamp(t * raw.sample_rate, 0.0, raw.frame_count - 1.0);
    const int f = std::min(static_cast<int>(u), raw.frame_count - 1), g = std::min(f + 1, raw.frame_count - 1);
    const float a = static_cast<float>(u - f);
    for (int c = 0; c < raw.channel_count(); ++c) values[c] = raw.value(c, f) + a * (raw.value(c, g) - raw.value(c, f));
    ComputeLocalPose<float>(*raw.skeleton, values.data(), 1, out);
    benchmark::DoNotOptimize(out.data());
    t += dt;
    if (t > duration) t = 0;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["bytes"] = static_cast<double>(raw.samples.size() * 4);
}

}  // namespace

void SetDataDir(const std::string& dir) { g_data_dir = dir; }

void RegisterRuntimeBenchmarks() {
  LoadClips();
  for (const BakedClip& c : Clips()) {
    benchmark::RegisterBenchmark(("BM_SamplePose/" + c.name).c_str(), SamplePose, &c);
    benchmark::RegisterBenchmark(("BM_SamplePoseRandom/" + c.name).c_str(), SamplePoseRandom, &c);
    benchmark::RegisterBenchmark(("BM_SamplePoseCold/" + c.name).c_str(), SamplePoseCold, &c, Eviction::kSweep)->Iterations(2000)->UseManualTime();
    benchmark::RegisterBenchmark(("BM_SamplePoseColdClip/" + c.name).c_str(), SamplePoseCold, &c, Eviction::kFlushClip)->Iterations(2000)->UseManualTime();
    benchmark::RegisterBenchmark(("BM_SampleMasked/" + c.name).c_str(), SampleMasked, &c);
    benchmark::RegisterBenchmark(("BM_Blend2Masked/" + c.name).c_str(), Blend2Masked, &c);
    benchmark::RegisterBenchmark(("BM_LocalToModel/" + c.name).c_str(), LocalToModelBench, &c);
    benchmark::RegisterBenchmark(("BM_AimIk/" + c.name).c_str(), AimIkBench, &c);
    benchmark::RegisterBenchmark(("BM_TwoBoneIk/" + c.name).c_str(), TwoBoneIkBench, &c);
    benchmark::RegisterBenchmark(("BM_Pipeline/" + c.name).c_str(), Pipeline, &c)->Arg(1)->Arg(1000)->Arg(4000);
    benchmark::RegisterBenchmark(("BM_RawSamplePose/" + c.name).c_str(), RawSamplePose, &c);
  }
}

}  // namespace wavanim::bench
