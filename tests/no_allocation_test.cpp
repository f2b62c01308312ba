// The per-frame path (sampling, blending, local-to-model, aim IK, root
// motion, events, sync groups) makes no heap allocation: global operator new
// is replaced to count calls, and a frame loop over forward playback, random
// seeks, masks and foot correction must leave the count unchanged. Own
// executable: the replacement is global.
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <vector>

#include "wavanim/bake/codec/annotated_bake.h"
#include "wavanim/bake/codec/foot_correction.h"
#include "wavanim/bake/codec/wavelet_clip_encoder.h"
#include "wavanim/bake/synthetic_walk.h"
#include "wavanim/runtime/aim_ik_job.h"
#include "wavanim/runtime/blending_job.h"
#include "wavanim/runtime/clip_events.h"
#include "wavanim/runtime/joint_mask.h"
#include "wavanim/runtime/local_to_model.h"
#include "wavanim/runtime/root_motion.h"
#include "wavanim/runtime/sampling_job.h"
#include "wavanim/synthesis/motion_synthesizer.h"
#include "wavanim/synthesis/sensor_simulation.h"
#include "wavanim/synthesis/synthesis_training.h"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(size ? size : 1);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return operator new(size, std::nothrow); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

int main() {
  using namespace wavanim;
  SyntheticWalkOptions o;
  o.frames = 300;
  const ImportedClip walk = MakeSyntheticWalk(o);
  BakeSettings settings;
  settings.value = 0.05;
  settings.foot_joints = DetectFeet(*walk.clip.skeleton);
  AnnotationOptions annotations;  // a root-motion track and sync markers, for the jobs that read them
  annotations.root_motion = RootMotionMode::kPlanar;
  for (double t = 0.0; t < 2.4; t += 0.55) annotations.events.push_back({t, t < 1.0 ? "foot_down_l" : "foot_down_r", ClipEventKind::kSyncMarker});
  const BakeResult baked = BakeAnnotatedClip(walk.clip, settings, annotations).result;
  WaveletClipFile file;
  if (!file.Assign({reinterpret_cast<const std::byte*>(baked.bytes.data()), baked.bytes.size()}, "walk").empty()) return 2;
  const Skeleton& skeleton = *walk.clip.skeleton;
  const int n = skeleton.joint_count();
  SamplingContext a(file.clip()), b(file.clip());
  std::vector<Transform> pa(n), pb(n), blended(n), rest(n);
  std::vector<glm::mat4> model(n);
  std::vector<float> upper(n, 0.0f), lower(n, 1.0f);
  SetSubtreeWeight(skeleton, "Spine", 1.0f, upper);
  SetSubtreeWeight(skeleton, "Spine", 0.0f, lower);
  std::vector<std::uint8_t> upper_mask(n), lower_mask(n);
  for (int j = 0; j < n; ++j) upper_mask[j] = upper[j] > 0, lower_mask[j] = lower[j] > 0;
  RestPose(skeleton, rest);
  ClipBasePose base_pose;
  if (!base_pose.Build(file.clip(), skeleton).empty()) return 2;
  SamplingJob sa, sb;
  sa.clip = sb.clip = &file.clip();
  sa.skeleton = sb.skeleton = &skeleton;
  sa.base_pose = &base_pose;  // sb converts every joint: both paths are checked
  sa.context = &a, sb.context = &b;
  sa.output = pa, sb.output = pb;
  sa.joint_mask = lower_mask, sb.joint_mask = upper_mask;
  sb.loop = true;
  const BlendLayer base{pa, 1.0f, lower}, overlay{pb, 1.0f, upper};
  BlendingJob blend;
  blend.layers = {&base, 1};
  blend.override_layers = {&overlay, 1};
  blend.rest_pose = rest;
  blend.output = blended;
  // A look-at of the head, neck and spine (the walk's names).
  const int chain[] = {skeleton.FindJoint("Head"), skeleton.FindJoint("Neck"), skeleton.FindJoint("Spine")};
  const float aim_weights[] = {0.4f, 0.4f, 1.0f};
  AimIkJob aim;
  aim.skeleton = &skeleton;
  aim.chain = chain;
  aim.weights = aim_weights;
  aim.local = blended;
  aim.model = model;
  // Sensor-driven synthesis (synthesis/): every method, streamed.
  const SensorLayout sensors = DefaultAccelerometerLayout(skeleton);
  const SensorStream stream = SimulateSensors(walk.clip, sensors, DeviceModel{});
  const SynthesisPoseLayout pose_layout = SynthesisPoseLayout::FromSkeleton(skeleton);
  SynthesisSequence sequence;
  sequence.sensors = Eigen::Map<const Eigen::MatrixXf>(stream.values.data(), stream.channel_count(), stream.frame_count()).cast<double>();
  sequence.poses = ClipPoses(walk.clip, pose_layout, NearestFrames(walk.clip, stream));
  std::vector<SynthesisModel> models;
  for (const SynthesisMethod method : {SynthesisMethod::kClusterRbf, SynthesisMethod::kNearest, SynthesisMethod::kLinear, SynthesisMethod::kExperts,
                                       SynthesisMethod::kNeighbours}) {
    SynthesisTrainingOptions training;
    training.method = method;
    training.clusters = 3, training.experts = 3, training.database_frames = 150, training.lle.dimensions = 3;
    models.push_back(TrainSynthesisModel({sequence}, sensors, stream.rate(), walk.clip.skeleton, pose_layout, 1.0, training));
  }
  std::vector<MotionSynthesizer> synthesizers;
  for (const SynthesisModel& m : models) synthesizers.emplace_back(m);

  RootMotionTrack track;
  if (!track.Bind(file.clip()).empty()) return 2;
  SamplingContext track_context(track.clip());
  Transform world, delta;
  RootMotionJob move{&track, 0.0f, 0.0f, true, &track_context, &delta};
  ClipEvent crossed[4];
  float follower = 0.0f;

  const long before = g_allocations.load();
  for (MotionSynthesizer& synth : synthesizers)
    for (int f = 0; f < stream.frame_count(); ++f)
      if (synth.Push({stream.frame(f), static_cast<std::size_t>(stream.channel_count())}).empty()) return 3;
  unsigned seed = 1;
  for (int frame = 0; frame < 2000; ++frame) {
    sa.time = frame / 60.0f;
    seed = seed * 1664525u + 1013904223u;
    sb.time = (seed >> 8) / 65536.0f;  // random seeks, looping
    if (!sa.Run() || !sb.Run() || !blend.Run()) return 3;
    LocalToModel<float>(skeleton, blended, model);
    LocalToModelFrom<float>(skeleton, 3, blended, model);
    aim.target = glm::vec3(std::sin(frame * 0.01f), 1.6f, 2.0f);
    if (!aim.Run()) return 3;
    move.from = sa.time;
    move.to = sa.time + 1.0f / 60.0f;
    if (!move.Run()) return 3;
    world = Compose(world, delta);
    if (EventsCrossed(file.clip(), move.from, move.to, true, crossed) < 0) return 3;
    follower = SyncedTime(file.clip(), std::fmod(sa.time, file.clip().duration()), file.clip(), follower);
  }
  const long made = g_allocations.load() - before;
  std::printf("per-frame path: %ld heap allocations over 2000 frames and %d sensor frames of 5 synthesizers (moved %.2f m, follower at %.2f s)\n",
              made, stream.frame_count(), glm::length(world.translation), follower);
  return made == 0 ? 0 : 1;
}
