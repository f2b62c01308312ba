// The wavelet clip codec: error targets are met as measured by an independent
// decode, bytes are deterministic, the sampler agrees with the reference
// decoder, and the reader rejects every corruption.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>

#include "codec_support.h"
#include "test_support.h"
#include "wavanim/bake/codec/clip_signals.h"
#include "wavanim/bake/codec/reference_decoder.h"
#include "wavanim/bake/codec/wavelet_clip_writer.h"
#include "wavanim/base/error.h"
#include "wavanim/bake/metrics.h"
#include "wavanim/runtime/crc32.h"
#include "wavanim/runtime/joint_mask.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/packed_clip_builder.h"
#include "wavanim/runtime/sampling_job.h"
#include "wavanim/runtime/two_bone_ik.h"
#include "wavanim/bake/codec/foot_correction.h"

namespace wavanim {
namespace {

using testing::LoadBaked;
using testing::Walk;

TEST(ClipSignals, RoundTripThroughSignalsIsExactForEulerAndQuaternionClips) {
  for (const ImportedClip& clip : {Walk(300), testing::QuaternionWalk(300)}) {
    const ClipSignals signals = ExtractSignals(clip.clip);
    Clip back;
    back.skeleton = clip.clip.skeleton;
    back.sample_rate = clip.clip.sample_rate;
    back.Allocate(clip.clip.frame_count);
    SignalsToClip(signals, &back);
    const ErrorReport r = MeasureError(clip.clip, back);
    EXPECT_LT(r.max_virtual_vertex_error_cm, 1e-4);
    // Unwrapped: no sample-to-sample jump of an angle signal beyond a few degrees.
    for (const ClipSignal& s : signals.signals) {
      if (s.kind < wclip::SignalKind::kEulerX || s.kind > wclip::SignalKind::kRotationVectorZ) continue;
      for (std::size_t f = 1; f < s.values.size(); ++f) ASSERT_LT(std::abs(s.values[f] - s.values[f - 1]), 0.2) << f;
    }
  }
}

TEST(ClipSignals, EulerJointsRoundTripThroughRotationVectors) {
  const ImportedClip walk = Walk(300);
  const std::vector<std::uint8_t> all(walk.clip.skeleton->joint_count(), 1);
  const ClipSignals signals = ExtractSignals(walk.clip, all);
  int vector_joints = 0;
  for (int j = 0; j < walk.clip.skeleton->joint_count(); ++j)
    vector_joints += signals.rotation_source[j] == wclip::RotationSource::kRotationVector;
  EXPECT_GT(vector_joints, 10);
  Clip back;
  back.skeleton = walk.clip.skeleton;
  back.sample_rate = walk.clip.sample_rate;
  back.Allocate(walk.clip.frame_count);
  SignalsToClip(signals, &back);
  EXPECT_LT(MeasureError(walk.clip, back).max_virtual_vertex_error_cm, 1e-4);
  // Sign-continuous: no sample-to-sample jump of a rotation-vector signal.
  for (const ClipSignal& s : signals.signals) {
    if (s.kind < wclip::SignalKind::kRotationVectorX || s.kind > wclip::SignalKind::kRotationVectorZ) continue;
    for (std::size_t f = 1; f < s.values.size(); ++f) ASSERT_LT(std::abs(s.values[f] - s.values[f - 1]), 0.2) << f;
  }
}

TEST(Codec, EveryTargetIsMetAsMeasuredByTheReferenceDecoder) {
  const ImportedClip walk = Walk(240);
  for (const BakeTarget target : {BakeTarget::kMaxVirtualVertexError, BakeTarget::kPositionalDistortion}) {
    for (const double value : {0.01, 0.1, 1.0}) {
      BakeSettings s;
      s.target = target;
      s.value = value;
      s.selection = value == 0.1 ? Selection::kOptimized : Selection::kStandard;  // the optimized pass once per target kind
      const BakeResult r = BakeWaveletClip(walk.clip, s);
      ASSERT_TRUE(r.target_met) << value;
      WaveletClipFile file = LoadBaked(r.bytes);
      const ErrorReport e = MeasureError(walk.clip, DecodeWaveletClip(file.clip(), walk.clip.skeleton));
      const double measured = target == BakeTarget::kPositionalDistortion ? e.positional_distortion_cm : e.max_virtual_vertex_error_cm;
      EXPECT_LE(measured, value) << value;
      // The search does not stop far below the target (it would waste bytes).
      EXPECT_GT(measured, 0.3 * value) << value;
    }
  }
}

TEST(Codec, EulerJointsAsRotationVectorsMeetTheTargetAndAutoKeepsTheSmaller) {
  const ImportedClip walk = Walk(120);
  for (const BakeTarget target : {BakeTarget::kMaxVirtualVertexError, BakeTarget::kPositionalDistortion}) {
    BakeSettings s;
    s.target = target;
    s.value = 0.1;
    s.rotation_signals = RotationSignals::kRotationVector;
    const BakeResult vector = BakeWaveletClip(walk.clip, s);
    ASSERT_TRUE(vector.target_met);
    EXPECT_GT(vector.rotation_vector_joints, 10);
    WaveletClipFile file = LoadBaked(vector.bytes);
    const ErrorReport e = MeasureError(walk.clip, DecodeWaveletClip(file.clip(), walk.clip.skeleton));
    EXPECT_LE(target == BakeTarget::kPositionalDistortion ? e.positional_distortion_cm : e.max_virtual_vertex_error_cm, 0.1);
    s.rotation_signals = RotationSignals::kSource;
    const BakeResult euler = BakeWaveletClip(walk.clip, s);
    EXPECT_EQ(euler.rotation_vector_joints, 0);
    s.rotation_signals = RotationSignals::kAuto;
    const BakeResult chosen = BakeWaveletClip(walk.clip, s);
    EXPECT_EQ(chosen.bytes, vector.bytes.size() < euler.bytes.size() ? vector.bytes : euler.bytes);
  }
}

TEST(Codec, AutoLevelsKeepTheSmallestOfZeroToFour) {
  const ImportedClip walk = Walk(100);
  BakeSettings s;
  s.value = 0.1;
  s.coding = ClipCoding::kRange;
  s.selection = Selection::kStandard;
  std::size_t smallest = SIZE_MAX;
  int best_levels = 0;
  for (int levels = 0; levels <= 4; ++levels) {
    s.levels = levels;
    const BakeResult r = BakeWaveletClip(walk.clip, s);
    ASSERT_TRUE(r.target_met);
    EXPECT_EQ(r.levels, levels);
    if (r.bytes.size() < smallest) smallest = r.bytes.size(), best_levels = levels;
  }
  s.levels = kLevelsAuto;
  const BakeResult chosen = BakeWaveletClip(walk.clip, s);
  EXPECT_EQ(chosen.bytes.size(), smallest);
  EXPECT_EQ(chosen.levels, best_levels);
}

// The level race runs one independent search per level count, so its asset
// is the very asset a bake at the level it chose writes; with the standard
// selection (no coarsening passes to race through) it is the smallest of the
// level counts 0 .. kRaceLevels.
TEST(Codec, TheLevelRaceKeepsTheAssetOfTheLevelItChose) {
  EXPECT_EQ(DefaultLevels(BakeTarget::kMaxVirtualVertexError), kLevelsRace);
  EXPECT_EQ(DefaultLevels(BakeTarget::kPositionalDistortion), 3);
  EXPECT_EQ(DefaultLevels(BakeTarget::kRatio), 3);
  const ImportedClip walk = Walk(100);
  BakeSettings s;
  s.value = 0.05;
  s.coding = ClipCoding::kRange;  // the resident form has 0 levels: no race
  const BakeResult race = BakeWaveletClip(walk.clip, s);  // the default: the race, optimised selection
  ASSERT_TRUE(race.target_met);
  ASSERT_GE(race.levels, 0);
  ASSERT_LE(race.levels, kRaceLevels);
  BakeSettings fixed = s;
  fixed.levels = race.levels;
  const BakeResult at_level = BakeWaveletClip(walk.clip, fixed);
  EXPECT_EQ(race.bytes, at_level.bytes);
  EXPECT_GT(race.evaluations, at_level.evaluations);  // the other level counts were searched too

  s.selection = Selection::kStandard;
  std::size_t smallest = SIZE_MAX;
  int best_levels = -1;
  for (int levels = 0; levels <= kRaceLevels; ++levels) {
    fixed = s;
    fixed.levels = levels;
    const std::size_t size = BakeWaveletClip(walk.clip, fixed).bytes.size();
    if (size < smallest) smallest = size, best_levels = levels;
  }
  const BakeResult standard = BakeWaveletClip(walk.clip, s);
  EXPECT_EQ(standard.bytes.size(), smallest);
  EXPECT_EQ(standard.levels, best_levels);
  s.target = BakeTarget::kPositionalDistortion;
  EXPECT_EQ(BakeWaveletClip(walk.clip, s).levels, 3);
  s.target = BakeTarget::kRatio;  // sizes do not rank a ratio target's assets: no race
  s.value = 20;
  s.levels = kLevelsRace;
  EXPECT_EQ(BakeWaveletClip(walk.clip, s).levels, 3);
}

TEST(Codec, LooserTargetsGiveSmallerFilesAndRatioTargetsAreReached) {
  const ImportedClip walk = Walk(240);
  std::size_t previous = SIZE_MAX;
  for (const double value : {0.005, 0.05, 0.5}) {
    BakeSettings s;
    s.value = value;
    s.selection = Selection::kStandard;
    const std::size_t size = BakeWaveletClip(walk.clip, s).bytes.size();
    EXPECT_LT(size, previous);
    previous = size;
  }
  BakeSettings s;
  s.target = BakeTarget::kRatio;
  s.value = 20;
  const BakeResult r = BakeWaveletClip(walk.clip, s);
  EXPECT_TRUE(r.target_met);
  EXPECT_GE(RawClipBytes(walk.clip) / r.bytes.size(), 20.0);
}

TEST(Codec, OptimizedSelectionIsNeverLargerThanStandard) {
  const ImportedClip walk = Walk(200);
  BakeSettings s;
  s.value = 0.05;
  s.selection = Selection::kStandard;
  const BakeResult standard = BakeWaveletClip(walk.clip, s);
  s.selection = Selection::kOptimized;
  const BakeResult optimized = BakeWaveletClip(walk.clip, s);
  EXPECT_TRUE(optimized.target_met);
  EXPECT_LE(optimized.bytes.size(), standard.bytes.size());
}

TEST(Codec, SameInputSameBytes) {
  const ImportedClip walk = Walk(150);
  BakeSettings s;
  s.value = 0.02;
  EXPECT_EQ(BakeWaveletClip(walk.clip, s).bytes, BakeWaveletClip(walk.clip, s).bytes);
}

TEST(Codec, PerJointErrorScaleTightensThatSubtree) {
  const ImportedClip walk = Walk(200);
  BakeSettings s;
  s.value = 0.5;
  s.selection = Selection::kStandard;
  const BakeResult plain = BakeWaveletClip(walk.clip, s);
  s.joint_error_scale = {{"LeftHand", 0.1}};
  const BakeResult tight = BakeWaveletClip(walk.clip, s);
  const int hand = walk.clip.skeleton->FindJoint("LeftHand");
  EXPECT_LE(tight.error.per_joint_max_virtual_vertex_error_cm[hand], 0.05 + 1e-9);
  EXPECT_GT(plain.error.per_joint_max_virtual_vertex_error_cm[hand], 0.05);
  s.joint_error_scale = {{"NoSuchJoint", 0.1}};
  EXPECT_THROW(BakeWaveletClip(walk.clip, s), Error);
}

TEST(Codec, QuaternionClipsWithHemisphereFlipsCompress) {
  const ImportedClip walk = testing::QuaternionWalk(200);
  BakeSettings s;
  s.value = 0.01;
  s.selection = Selection::kStandard;
  const BakeResult r = BakeWaveletClip(walk.clip, s);
  EXPECT_TRUE(r.target_met);
  // The sign flips cost nothing: the asset is about as small as the Euler clip's.
  const BakeResult euler = BakeWaveletClip(Walk(200).clip, s);
  EXPECT_LT(r.bytes.size(), 1.5 * euler.bytes.size());
}

TEST(Codec, SingleFrameAndTinyClips) {
  for (const int frames : {1, 2, 3, 5}) {
    const ImportedClip walk = Walk(frames);
    BakeSettings s;
    const BakeResult r = BakeWaveletClip(walk.clip, s);
    EXPECT_TRUE(r.target_met) << frames;
    WaveletClipFile file = LoadBaked(r.bytes);
    EXPECT_EQ(file.clip().frame_count(), frames);
  }
}

void ExpectSamplerMatchesReferenceCorrected(const ImportedClip& clip, const WaveletClip& wc, const Clip& reference);

TEST(FootCorrection, TwoBoneIkReachesReachableTargetsAndKeepsTheBendPlane) {
  // A leg along -y: hip at the origin, knee 0.4 below, foot 0.4 below that, slightly bent forward.
  TransformT<double> parent, hip, knee, foot;
  knee.translation = {0, -0.4, 0};
  knee.rotation = glm::angleAxis(0.3, glm::dvec3(1, 0, 0));
  foot.translation = {0, -0.4, 0};
  auto foot_position = [&]() {
    const glm::dquat g_hip = parent.rotation * hip.rotation;
    const glm::dvec3 b = parent.translation + g_hip * knee.translation;
    return b + g_hip * knee.rotation * foot.translation;
  };
  for (const glm::dvec3 target : {glm::dvec3(0.1, -0.6, 0.2), glm::dvec3(-0.2, -0.5, -0.1), glm::dvec3(0.0, -0.3, 0.05)}) {
    hip = TransformT<double>();
    knee.rotation = glm::angleAxis(0.3, glm::dvec3(1, 0, 0));
    TwoBoneIk<double>(parent, &hip, &knee, foot, target);
    EXPECT_LT(glm::length(foot_position() - target), 1e-9);
    // Bone lengths are rigid; the knee still bends about its own x axis.
    const glm::dvec3 k = hip.rotation * knee.translation;
    EXPECT_NEAR(glm::length(k), 0.4, 1e-12);
    const glm::dvec3 bend_axis = glm::normalize(glm::axis(knee.rotation));
    EXPECT_GT(std::abs(bend_axis.x), 1 - 1e-9);
  }
  // Out of reach: the leg straightens towards it.
  hip = TransformT<double>();
  TwoBoneIk<double>(parent, &hip, &knee, foot, {0, -2.0, 0});
  EXPECT_NEAR(foot_position().y, -0.8, 1e-3);
}

TEST(FootCorrection, CorrectionCutsFootErrorAtTheSameTarget) {
  const ImportedClip walk = Walk(240);
  BakeSettings s;
  s.target = BakeTarget::kPositionalDistortion;
  s.value = 0.5;
  s.selection = Selection::kStandard;
  const BakeResult plain = BakeWaveletClip(walk.clip, s);
  s.foot_joints = DetectFeet(*walk.clip.skeleton);
  s.foot_error_cm = 0.05;  // the correction signals' own tolerance
  ASSERT_EQ(s.foot_joints.size(), 2u);
  const BakeResult corrected = BakeWaveletClip(walk.clip, s);
  ASSERT_TRUE(corrected.target_met);
  // Every frame counts as contact here (the synthetic walk slides its feet).
  FootContactOptions all;
  all.height_cm = 1e9;
  all.speed_cm_s = 1e9;
  WaveletClipFile a = LoadBaked(plain.bytes), b = LoadBaked(corrected.bytes);
  Clip da = DecodeWaveletClip(a.clip(), walk.clip.skeleton), db = DecodeWaveletClip(b.clip(), walk.clip.skeleton);
  ApplyFootCorrection(b.clip(), &db);
  const FootContactReport ea = MeasureFootContact(walk.clip, da, s.foot_joints, all);
  const FootContactReport eb = MeasureFootContact(walk.clip, db, s.foot_joints, all);
  EXPECT_EQ(ea.contact_frames, 2 * 240);
  EXPECT_LT(eb.mean_error_cm, 0.5 * ea.mean_error_cm) << ea.mean_error_cm << " -> " << eb.mean_error_cm;
  EXPECT_EQ(b.clip().feet().size(), 2u);
  // The runtime sampler applies the same correction.
  ExpectSamplerMatchesReferenceCorrected(walk, b.clip(), db);
}

// ---- the runtime sampler against the reference decoder ----

// The sampler against the reference decoder on one loaded clip.
void ExpectClipSamplesMatchReference(const WaveletClip& wc, const std::shared_ptr<const Skeleton>& skeleton_ptr) {
  const Skeleton& skeleton = *skeleton_ptr;
  ASSERT_EQ(wc.CheckSkeleton(skeleton), "");
  const Clip reference = DecodeWaveletClip(wc, skeleton_ptr);
  SamplingContext context(wc);
  std::vector<Transform> sampled(skeleton.joint_count()), expected(skeleton.joint_count());
  SamplingJob job;
  job.clip = &wc;
  job.skeleton = &skeleton;
  job.context = &context;
  job.output = sampled;
  auto compare = [&](const char* what, float t) {
    for (int j = 0; j < skeleton.joint_count(); ++j) {
      const float d = std::abs(glm::dot(sampled[j].rotation, expected[j].rotation));
      ASSERT_GT(d, 1.0f - 1e-5f) << what << " t=" << t << " joint " << skeleton.joints[j].name;
      for (int a = 0; a < 3; ++a)
        ASSERT_NEAR(sampled[j].translation[a], expected[j].translation[a], 1e-5f * (1.0f + std::abs(expected[j].translation[a])))
            << what << " t=" << t << " joint " << j;
    }
  };
  // Every stored frame, forward (the cursor cache path), then backward.
  for (const bool backward : {false, true}) {
    for (int i = 0; i < wc.frame_count(); ++i) {
      const int f = backward ? wc.frame_count() - 1 - i : i;
      job.time = static_cast<float>(f / static_cast<double>(wc.sample_rate()));
      ASSERT_TRUE(job.Run());
      ClipFrameLocalPose<float>(reference, f, expected);
      compare(backward ? "backward" : "forward", job.time);
    }
  }
  // Random non-integer times: linear interpolation of the reference's signals.
  const ClipSignals signals = DecodeSignals(wc, skeleton);
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> uniform(0.0f, wc.duration());
  for (int k = 0; k < 200; ++k) {
    job.time = uniform(rng);
    ASSERT_TRUE(job.Run());
    int f;
    float alpha;
    ClipFrameAt(wc, job.time, false, &f, &alpha);
    const int g = std::min(f + 1, wc.frame_count() - 1);
    ClipSignals mix = signals;
    for (ClipSignal& s : mix.signals) s.values = {s.values[f] + alpha * (s.values[g] - s.values[f])};
    Clip one;
    one.skeleton = skeleton_ptr;
    one.Allocate(1);
    SignalsToClip(mix, &one);
    ClipFrameLocalPose<float>(one, 0, expected);
    compare("random", job.time);
  }
}

void ExpectSamplerMatchesReference(const ImportedClip& clip, BakeSettings settings) {
  settings.fixed_tolerance_cm = 0.005;  // the sampler is under test, not the search
  WaveletClipFile file = LoadBaked(BakeWaveletClip(clip.clip, settings).bytes);
  ExpectClipSamplesMatchReference(file.clip(), clip.clip.skeleton);
}

// The packed clip `wc` rebuilt with animated signal `flat` flattened to its
// approximation bias: every width 0, so it stores no lanes and sits after
// the lanes in value order. The baker marks such a signal constant, but a
// valid file may hold one and the sampler must play it.
std::string WithFlatSignal(const WaveletClip& wc, int flat) {
  std::vector<wclip::AnimatedEntry> animated(wc.animated().begin(), wc.animated().end());
  for (std::uint8_t& w : animated[flat].width) w = 0;
  std::vector<std::vector<std::int32_t>> q;
  for (int a = 0; a < static_cast<int>(animated.size()); ++a) {
    q.emplace_back(static_cast<std::size_t>(wc.frame_count()));
    wc.ReadQuantised(a, q.back().data());
    if (a == flat)
      for (int i = 0; i < wc.frame_count(); ++i) q[a][i] = i < wc.SegmentLength(0) ? animated[a].approximation_bias : 0;
  }
  return testing::PackedClipWith(wc, animated, q);
}

// The reference decoder's cache (kept by the bake's search) never changes a
// decode: clips decoded one after another with it equal their decodes without.
TEST(ReferenceDecoder, TheCacheGivesTheSameClip) {
  const ImportedClip walk = Walk(120);
  std::vector<std::string> assets;
  for (const double tolerance : {0.01, 0.2, 0.2, 0.05}) {
    BakeSettings s;
    s.fixed_tolerance_cm = tolerance;
    s.rotation_signals = RotationSignals::kRotationVector;
    assets.push_back(BakeWaveletClip(walk.clip, s).bytes);
  }
  DecodeCache cache;
  for (const std::string& bytes : assets) {
    WaveletClipFile file = LoadBaked(bytes);
    const Clip cached = DecodeWaveletClip(file.clip(), walk.clip.skeleton, &cache);
    const Clip fresh = DecodeWaveletClip(file.clip(), walk.clip.skeleton);
    ASSERT_EQ(cached.frame_count, fresh.frame_count);
    for (int c = 0; c < walk.clip.skeleton->channel_count(); ++c) {
      const auto a = cached.channel(c), b = fresh.channel(c);
      ASSERT_TRUE(std::equal(a.begin(), a.end(), b.begin())) << "channel " << c;
    }
  }
}

TEST(Sampler, PlaysASignalThatStoresNoLanes) {
  const ImportedClip walk = Walk(150);
  BakeSettings fixed;
  fixed.fixed_tolerance_cm = 0.005;
  fixed.coding = ClipCoding::kPacked;
  WaveletClipFile baked = LoadBaked(BakeWaveletClip(walk.clip, fixed).bytes);
  for (const int flat : {0, static_cast<int>(baked.clip().animated_count()) / 2}) {
    WaveletClipFile file = LoadBaked(WithFlatSignal(baked.clip(), flat));
    ASSERT_LT(file.clip().planes().lane_count, file.clip().animated_count());
    ExpectClipSamplesMatchReference(file.clip(), walk.clip.skeleton);
  }
}

// (defined below) the sampler's foot-corrected poses against the reference's at every frame.
void ExpectSamplerMatchesReferenceCorrected(const ImportedClip& clip, const WaveletClip& wc, const Clip& reference) {
  const Skeleton& skeleton = *clip.clip.skeleton;
  SamplingContext context(wc);
  std::vector<Transform> sampled(skeleton.joint_count()), expected(skeleton.joint_count());
  SamplingJob job;
  job.clip = &wc;
  job.skeleton = &skeleton;
  job.context = &context;
  job.output = sampled;
  for (int f = 0; f < wc.frame_count(); ++f) {
    job.time = static_cast<float>(f / static_cast<double>(wc.sample_rate()));
    ASSERT_TRUE(job.Run());
    ClipFrameLocalPose<float>(reference, f, expected);
    for (int j = 0; j < skeleton.joint_count(); ++j)
      ASSERT_GT(std::abs(glm::dot(sampled[j].rotation, expected[j].rotation)), 1.0f - 2e-5f) << "frame " << f << " joint " << skeleton.joints[j].name;
  }
}

TEST(Sampler, AgreesWithTheReferenceDecoderAtEveryFrameAndRandomTimes) {
  BakeSettings s;
  s.value = 0.01;
  ExpectSamplerMatchesReference(Walk(203), s);
  ExpectSamplerMatchesReference(testing::QuaternionWalk(97), s);
  ExpectSamplerMatchesReference(Walk(50), s);
  // The packed form, with wavelet levels.
  s.coding = ClipCoding::kRange;
  s.levels = 7;
  ExpectSamplerMatchesReference(Walk(400), s);
  s.levels = 0;
  ExpectSamplerMatchesReference(Walk(50), s);
  // Euler joints coded as rotation vectors: the sampler plays exp(v), the
  // reference writes the Euler angles back.
  s.levels = 3;
  s.rotation_signals = RotationSignals::kRotationVector;
  ExpectSamplerMatchesReference(Walk(203), s);
}

TEST(Sampler, MaskedJointsAreNotWrittenAndLoopingWraps) {
  const ImportedClip walk = Walk(121);
  BakeSettings fixed;
  fixed.fixed_tolerance_cm = 0.01;
  const BakeResult r = BakeWaveletClip(walk.clip, fixed);
  WaveletClipFile file = LoadBaked(r.bytes);
  const Skeleton& skeleton = *walk.clip.skeleton;
  SamplingContext context(file.clip());
  std::vector<Transform> out(skeleton.joint_count()), full(skeleton.joint_count());
  std::vector<std::uint8_t> mask(skeleton.joint_count(), 0);
  mask[skeleton.FindJoint("LeftUpLeg")] = 1;
  Transform sentinel;
  sentinel.translation = glm::vec3(123.0f);
  std::fill(out.begin(), out.end(), sentinel);
  SamplingJob job;
  job.clip = &file.clip();
  job.skeleton = &skeleton;
  job.context = &context;
  job.output = out;
  job.joint_mask = mask;
  job.time = 0.3f;
  ASSERT_TRUE(job.Run());
  job.joint_mask = {};
  job.output = full;
  ASSERT_TRUE(job.Run());  // same frame: the unmasked joints are decoded now
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    if (mask[j]) {
      EXPECT_EQ(out[j].rotation, full[j].rotation);
    } else {
      EXPECT_EQ(out[j].translation, sentinel.translation) << j;
    }
  }
  // Looping: t + period samples as t.
  std::vector<Transform> wrapped(skeleton.joint_count());
  job.output = wrapped;
  job.loop = true;
  job.time = 0.3f + file.clip().duration();
  ASSERT_TRUE(job.Run());
  for (int j = 0; j < skeleton.joint_count(); ++j) EXPECT_GT(std::abs(glm::dot(wrapped[j].rotation, full[j].rotation)), 1.0f - 1e-4f);
  // Validate rejects a short output and a context too small for the clip.
  job.output = std::span<Transform>(wrapped).first(3);
  EXPECT_FALSE(job.Validate());
  SamplingContext small;  // never reserved
  job.output = wrapped;
  job.context = &small;
  EXPECT_FALSE(job.Run());
}

// A layer's mask decides which joints are decoded, never their values: the
// wholly selected planes go through the block path, the cut ones through the
// run path, and both must sum in the same order.
TEST(Sampler, AJointsPoseDoesNotDependOnTheMask) {
  const ImportedClip walk = Walk(241);
  BakeSettings fixed;
  fixed.fixed_tolerance_cm = 0.01;
  for (const int levels : {0, 1, 2, 3}) {  // 0: the resident form; else packed planes
    fixed.levels = levels;
    fixed.coding = levels == 0 ? ClipCoding::kResident : ClipCoding::kPacked;
    WaveletClipFile file = LoadBaked(BakeWaveletClip(walk.clip, fixed).bytes);
    const Skeleton& skeleton = *walk.clip.skeleton;
    std::vector<std::uint8_t> mask(skeleton.joint_count());
    for (int j = 0; j < skeleton.joint_count(); ++j) mask[j] = j % 3 != 2;  // cuts every plane into runs
    SamplingContext full_context(file.clip()), masked_context(file.clip());
    std::vector<Transform> full(skeleton.joint_count()), masked(skeleton.joint_count());
    std::mt19937 rng(11);
    for (int call = 0; call < 200; ++call) {
      // Forward steps, single frames, seeks between frames.
      const float t = call % 3 == 0 ? (rng() % 10000) * 1e-4f * file.clip().duration()
                                    : static_cast<float>(call / 3) / file.clip().sample_rate() * (call % 3 == 1 ? 1.0f : 1.37f);
      SamplingJob job;
      job.clip = &file.clip();
      job.skeleton = &skeleton;
      job.time = t;
      job.context = &full_context;
      job.output = full;
      ASSERT_TRUE(job.Run());
      job.joint_mask = mask;
      job.context = &masked_context;
      job.output = masked;
      ASSERT_TRUE(job.Run());
      for (int j = 0; j < skeleton.joint_count(); ++j) {
        if (mask[j] == 0) continue;
        ASSERT_EQ(std::memcmp(&full[j], &masked[j], sizeof(Transform)), 0) << "levels " << levels << " call " << call << " joint " << j;
      }
    }
  }
}

TEST(Sampler, TheCursorCacheNeverChangesAResult) {
  // One context over a long sequence of seeks (stored frames, fractions,
  // repeats, steps of one frame forward and back, jumps, mask changes) must
  // give what a fresh context gives for each call.
  const ImportedClip walk = Walk(150);
  BakeSettings fixed;
  fixed.fixed_tolerance_cm = 0.01;
  fixed.foot_joints = DetectFeet(*walk.clip.skeleton);
  WaveletClipFile file = LoadBaked(BakeWaveletClip(walk.clip, fixed).bytes);
  const WaveletClip& wc = file.clip();
  ASSERT_FALSE(wc.feet().empty());
  const Skeleton& skeleton = *walk.clip.skeleton;
  std::vector<std::uint8_t> legs(skeleton.joint_count(), 0), upper(skeleton.joint_count(), 1);
  for (int j = 0; j < skeleton.joint_count(); ++j)
    if (IsInSubtree(skeleton, j, skeleton.FindJoint("LeftUpLeg")) || IsInSubtree(skeleton, j, skeleton.FindJoint("RightUpLeg"))) legs[j] = 1, upper[j] = 0;
  legs[0] = 1;  // the feet are corrected only with their chain to the root
  const std::span<const std::uint8_t> masks[] = {{}, legs, upper};
  SamplingContext cached(wc);
  std::vector<Transform> a(skeleton.joint_count()), b(skeleton.joint_count());
  std::mt19937 rng(5);
  const float dt = 1.0f / wc.sample_rate();
  float t = 0.0f;
  for (int call = 0; call < 3000; ++call) {
    switch (rng() % 6) {
      case 0: t += dt; break;                                 // next stored frame
      case 1: t += 0.3f * dt; break;                          // within the pair, or into the next
      case 2: t -= dt; break;                                 // one back
      case 3: t = std::floor(t / dt) * dt; break;             // exactly on a stored frame
      case 4: t = (rng() % 1000) * 0.001f * wc.duration(); break;  // anywhere
      default: break;                                         // the same time again
    }
    t = std::clamp(t, 0.0f, wc.duration());
    const std::span<const std::uint8_t> mask = masks[call % 97 < 80 ? 0 : 1 + call % 2];
    SamplingContext fresh(wc);
    SamplingJob job;
    job.clip = &wc;
    job.skeleton = &skeleton;
    job.time = t;
    job.joint_mask = mask;
    job.context = &cached;
    job.output = a;
    ASSERT_TRUE(job.Run());
    job.context = &fresh;
    job.output = b;
    ASSERT_TRUE(job.Run());
    // A fresh context decodes a seek as one blended pass, a warm one may
    // interpolate two cached frames: equal up to float rounding.
    for (int j = 0; j < skeleton.joint_count(); ++j) {
      if (!mask.empty() && mask[j] == 0) continue;
      ASSERT_GT(std::abs(glm::dot(a[j].rotation, b[j].rotation)), 1.0f - 1e-6f) << "call " << call << " t=" << t << " joint " << j;
      for (int k = 0; k < 3; ++k)
        ASSERT_NEAR(a[j].translation[k], b[j].translation[k], 1e-5f * (1.0f + std::abs(b[j].translation[k]))) << "call " << call << " t=" << t << " joint " << j;
    }
  }
}

TEST(Sampler, TheBasePoseGivesTheSameBits) {
  // With a ClipBasePose only the joints with animated signals are converted;
  // every output must be bit-identical to the conversion of every joint, for
  // Euler, rotation-vector and rest joints, constant and animated signals,
  // masks, seeks, interpolated times and foot corrections.
  BakeSettings euler;  // a fixed tolerance: one bake, no search (the sampler is under test)
  euler.fixed_tolerance_cm = 0.05;
  euler.foot_joints = DetectFeet(*Walk(90).clip.skeleton);
  BakeSettings vectors = euler;
  vectors.rotation_signals = RotationSignals::kRotationVector;
  BakeSettings coarse;  // loose enough that some joints are constant or dropped
  coarse.fixed_tolerance_cm = 2.0;
  // A skeleton whose rest scales are not all 1: the base pose keeps nine
  // slots per animated joint instead of six.
  ImportedClip scaled = Walk(90);
  {
    Skeleton skeleton = *scaled.clip.skeleton;
    for (Joint& joint : skeleton.joints) joint.rest.scale = glm::vec3(1.0f, 1.25f, 0.8f);
    scaled.clip.skeleton = std::make_shared<const Skeleton>(std::move(skeleton));
  }
  const std::pair<ImportedClip, BakeSettings> cases[] = {
      {Walk(90), euler}, {Walk(90), vectors}, {testing::QuaternionWalk(90), coarse}, {scaled, vectors}};
  bool saw_static_joint = false, saw_constant = false, saw_six = false, saw_nine = false;
  for (const auto& [clip, settings] : cases) {
    WaveletClipFile file = LoadBaked(BakeWaveletClip(clip.clip, settings).bytes);
    const WaveletClip& wc = file.clip();
    const Skeleton& skeleton = *clip.clip.skeleton;
    ClipBasePose base;
    ASSERT_EQ(base.Build(wc, skeleton), "");
    ASSERT_TRUE(base.Fits(wc));
    saw_static_joint = saw_static_joint || base.animated_joints().size() < static_cast<std::size_t>(wc.joint_count());
    saw_constant = saw_constant || !wc.constants().empty();
    saw_six = saw_six || base.slots_per_joint() == 6;
    saw_nine = saw_nine || base.slots_per_joint() == 9;
    std::vector<std::uint8_t> upper(skeleton.joint_count(), 1);
    for (int j = 0; j < skeleton.joint_count(); ++j) upper[j] = j % 3 != 1;
    const std::span<const std::uint8_t> masks[] = {{}, upper};
    SamplingContext with_context(wc), without_context(wc);
    std::vector<Transform> a(skeleton.joint_count()), b(skeleton.joint_count());
    std::mt19937 rng(3);
    for (int call = 0; call < 300; ++call) {
      SamplingJob job;
      job.clip = &wc;
      job.skeleton = &skeleton;
      job.time = call % 4 == 0 ? (rng() % 1000) * 0.001f * wc.duration() : std::fmod(call * 0.37f / wc.sample_rate(), wc.duration());
      job.joint_mask = masks[call % 5 == 0];
      job.base_pose = &base;
      job.context = &with_context;
      job.output = a;
      ASSERT_TRUE(job.Run());
      job.base_pose = nullptr;
      job.context = &without_context;
      job.output = b;
      ASSERT_TRUE(job.Run());
      for (int j = 0; j < skeleton.joint_count(); ++j) {
        if (!job.joint_mask.empty() && job.joint_mask[j] == 0) continue;
        ASSERT_EQ(std::memcmp(&a[j], &b[j], sizeof(Transform)), 0) << "call " << call << " joint " << skeleton.joints[j].name;
      }
    }
  }
  EXPECT_TRUE(saw_static_joint);
  EXPECT_TRUE(saw_constant);
  EXPECT_TRUE(saw_six);
  EXPECT_TRUE(saw_nine);

  // A base pose is refused for another clip and built only for the clip's skeleton.
  const ImportedClip walk = Walk(60), other = Walk(61);
  WaveletClipFile one = LoadBaked(BakeWaveletClip(walk.clip, euler).bytes), two = LoadBaked(BakeWaveletClip(other.clip, euler).bytes);
  ClipBasePose base;
  ASSERT_EQ(base.Build(one.clip(), *walk.clip.skeleton), "");
  EXPECT_FALSE(base.Fits(two.clip()));
  SamplingContext context(two.clip());
  std::vector<Transform> out(walk.clip.skeleton->joint_count());
  SamplingJob job;
  job.clip = &two.clip();
  job.skeleton = other.clip.skeleton.get();
  job.base_pose = &base;
  job.context = &context;
  job.output = out;
  EXPECT_FALSE(job.Validate());
  Skeleton renamed = *walk.clip.skeleton;
  renamed.joints[1].name += "_x";
  EXPECT_NE(base.Build(one.clip(), renamed), "");
  EXPECT_FALSE(base.Fits(one.clip()));
}

// ---- the reader rejects corrupt assets ----

std::string FixChecksum(std::string bytes) {
  if (bytes.size() >= 16) {
    const std::uint32_t crc = Crc32(bytes.data() + 16, bytes.size() - 16);
    std::memcpy(bytes.data() + 12, &crc, 4);
  }
  return bytes;
}

std::string LoadError(const std::string& bytes) {
  WaveletClipFile file;
  return file.Assign({reinterpret_cast<const std::byte*>(bytes.data()), bytes.size()}, "x.wclip");
}

TEST(WclipReader, RejectsEveryTruncationAndEveryFlippedByte) {
  const ImportedClip walk = Walk(60);
  BakeSettings s;
  s.fixed_tolerance_cm = 0.05;
  const std::string bytes = BakeWaveletClip(walk.clip, s).bytes;
  ASSERT_EQ(LoadError(bytes), "");
  for (std::size_t n = 0; n < bytes.size(); ++n) ASSERT_NE(LoadError(bytes.substr(0, n)), "") << n;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::string bad = bytes;
    bad[i] = static_cast<char>(bad[i] ^ 0x40);
    ASSERT_NE(LoadError(bad), "") << "flipped byte " << i << " went unnoticed";
  }
}

using WclipFileTest = testing::ScratchDirTest;

TEST_F(WclipFileTest, OpensARegularFileAndRefusesFoldersDevicesAndFilesOverTheCap) {
  BakeSettings s;
  s.fixed_tolerance_cm = 0.05;
  const std::string bytes = BakeWaveletClip(Walk(60).clip, s).bytes;
  { std::ofstream(Path("walk.wclip"), std::ios::binary) << bytes; }
  WaveletClipFile file;
  EXPECT_EQ(file.Open(Path("walk.wclip")), "");
  EXPECT_EQ(file.clip().frame_count(), 60);
  const std::string over = file.Open(Path("walk.wclip"), WaveletClipFile::Expansion::kResident, bytes.size() - 1);
  EXPECT_NE(over.find("exceeds the limit"), std::string::npos) << over;
  EXPECT_EQ(file.clip().frame_count(), 0) << "a refused open must not keep the previous clip";
  EXPECT_NE(file.Open(dir_.string()).find("not a regular file"), std::string::npos);
  EXPECT_NE(file.Open("/dev/zero").find("not a regular file"), std::string::npos);
  EXPECT_NE(file.Open(Path("missing.wclip")).find("no such file"), std::string::npos);
}

TEST(WclipReader, NamesTheFieldOfACorruptHeaderBehindAValidChecksum) {
  const ImportedClip walk = Walk(60);
  BakeSettings fixed;
  fixed.fixed_tolerance_cm = 0.01;
  fixed.coding = ClipCoding::kPacked;  // the packed form: its fields are checked directly
  const std::string bytes = BakeWaveletClip(walk.clip, fixed).bytes;
  auto patched = [&](std::size_t offset, const void* value, std::size_t size) {
    std::string b = bytes;
    std::memcpy(b.data() + offset, value, size);
    return LoadError(FixChecksum(b));
  };
  const std::uint32_t huge = 0x7FFFFFF0u, zero = 0;
  const std::uint8_t levels = 9, wide = 30;
  const float nan = std::nanf("");
  EXPECT_NE(patched(32, &zero, 4).find("frame count"), std::string::npos);
  EXPECT_NE(patched(36, &nan, 4).find("sample rate"), std::string::npos);
  EXPECT_NE(patched(46, &levels, 1).find("level count"), std::string::npos);
  EXPECT_NE(patched(offsetof(wclip::Header, payload_offset), &huge, 4).find("payload"), std::string::npos);
  EXPECT_NE(patched(offsetof(wclip::Header, signal_table_offset), &huge, 4).find("signal table"), std::string::npos);
  EXPECT_NE(patched(offsetof(wclip::Header, segment_gain), &nan, 4).find("segment gain"), std::string::npos);
  wclip::Header h;
  std::memcpy(&h, bytes.data(), sizeof h);
  ASSERT_GT(h.animated_count, 0);
  EXPECT_NE(patched(h.animated_table_offset + 16, &wide, 1).find("width"), std::string::npos);
  EXPECT_NE(patched(h.animated_table_offset + 8, &huge, 4).find("reserved fields are not 0"), std::string::npos);
  // The coefficient planes follow from the widths: a changed width moves them,
  // a changed lane table entry or payload size does not match them.
  const std::uint8_t current_width = static_cast<std::uint8_t>(bytes[h.animated_table_offset + 16]);
  const std::uint8_t other_width = current_width > 16 ? 1 : 24;  // another lane size
  EXPECT_NE(patched(h.animated_table_offset + 16, &other_width, 1).find("coefficient planes need"), std::string::npos);
  const std::uint16_t wrong_lane = 7;
  EXPECT_NE(patched(h.payload_offset, &wrong_lane, 2).find("lane table entry 0"), std::string::npos);
  const std::uint32_t shorter = h.payload_size - 16;
  EXPECT_NE(patched(offsetof(wclip::Header, payload_size), &shorter, 4).find("payload"), std::string::npos);
  EXPECT_NE(patched(h.animated_table_offset, &nan, 4).find("step"), std::string::npos);
  EXPECT_NE(patched(6, "\xFE\xFF", 2).find("byte-order"), std::string::npos);
  // Misaligned buffers are refused rather than read.
  std::vector<std::byte> storage(bytes.size() + 16);
  std::byte* odd = storage.data() + (16 - reinterpret_cast<std::uintptr_t>(storage.data()) % 16) % 16 + 1;
  std::memcpy(odd, bytes.data(), bytes.size());
  WaveletClip view;
  EXPECT_NE(WaveletClip::Load({odd, bytes.size()}, &view).find("aligned"), std::string::npos);
}

TEST(WclipReader, RefusesTheWrongSkeletonAndReadsTheEmbeddedOne) {
  const ImportedClip walk = Walk(60);
  BakeSettings fixed;
  fixed.fixed_tolerance_cm = 0.01;
  const std::string bytes = BakeWaveletClip(walk.clip, fixed).bytes;
  WaveletClipFile file = LoadBaked(bytes);
  Skeleton embedded;
  ASSERT_EQ(ReadEmbeddedSkeleton(file.clip(), &embedded), "");
  EXPECT_EQ(embedded.LayoutHash(), walk.clip.skeleton->LayoutHash());
  EXPECT_EQ(embedded.joints[5].rest.translation, walk.clip.skeleton->joints[5].rest.translation);
  Skeleton renamed = *walk.clip.skeleton;
  renamed.joints[3].name = "Other";
  ASSERT_EQ(renamed.Finalize(), "");
  EXPECT_NE(file.clip().CheckSkeleton(renamed), "");
  EXPECT_THROW(DecodeWaveletClip(file.clip(), std::make_shared<Skeleton>(renamed)), Error);
  BakeSettings stripped = fixed;
  stripped.embed_skeleton = false;
  WaveletClipFile bare = LoadBaked(BakeWaveletClip(walk.clip, stripped).bytes);
  EXPECT_NE(ReadEmbeddedSkeleton(bare.clip(), &embedded), "");
  EXPECT_LT(bare.clip().size_bytes(), file.clip().size_bytes());
}

TEST(WclipWriter, WidthsAreTheSmallestThatHoldTheValues) {
  const std::int32_t a[] = {0, 0, 0};
  EXPECT_EQ(wclip::DetailWidth(a, 3), 0);
  const std::int32_t b[] = {-1, 0};
  EXPECT_EQ(wclip::DetailWidth(b, 2), 1);
  const std::int32_t c[] = {1};
  EXPECT_EQ(wclip::DetailWidth(c, 1), 2);
  const std::int32_t d[] = {-128, 127};
  EXPECT_EQ(wclip::DetailWidth(d, 2), 8);
  std::int32_t bias;
  const std::int32_t e[] = {5, 5};
  EXPECT_EQ(wclip::ApproximationWidth(e, 2, &bias), 0);
  EXPECT_EQ(bias, 5);
  const std::int32_t f[] = {-3, 4};
  EXPECT_EQ(wclip::ApproximationWidth(f, 2, &bias), 3);
  EXPECT_EQ(bias, -3);
}

}  // namespace
}  // namespace wavanim
