// Root motion, events and sync markers (docs/runtime.md#root-motion,
// #events): the split, the coded track and its deltas, the annotation
// section in every coding, events crossed, and sync groups.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "codec_support.h"
#include "wavanim/bake/codec/annotated_bake.h"
#include "wavanim/bake/events_json.h"
#include "wavanim/bake/foot_markers.h"
#include "wavanim/base/error.h"
#include "wavanim/runtime/crc32.h"
#include "wavanim/runtime/clip_events.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/root_motion.h"
#include "wavanim/runtime/sampling_job.h"

namespace wavanim {
namespace {

using testing::LoadBaked;
using testing::Walk;

BakeSettings FixedSettings(ClipCoding coding = ClipCoding::kResident, double tolerance_cm = 0.01) {
  BakeSettings s;
  s.fixed_tolerance_cm = tolerance_cm;
  s.coding = coding;
  s.levels = coding == ClipCoding::kResident ? 0 : 2;
  return s;
}

TransformT<double> RootAt(const Clip& clip, int frame) {
  std::vector<TransformT<double>> local(static_cast<std::size_t>(clip.skeleton->joint_count()));
  ClipFrameLocalPose<double>(clip, frame, local);
  return local[0];
}

void ExpectNear(const Transform& a, const Transform& b, float tolerance, const std::string& what) {
  EXPECT_LT(glm::length(a.translation - b.translation), tolerance) << what;
  EXPECT_GT(std::fabs(glm::dot(a.rotation, b.rotation)), 1.0f - tolerance) << what;
}

TEST(RootMotion, TheTrackTimesTheInPlaceRootIsTheSourceRootAndOtherJointsAreUntouched) {
  const ImportedClip walk = Walk(240);  // walks forward and turns 20 degrees a second
  for (const RootMotionMode mode : {RootMotionMode::kPlanar, RootMotionMode::kFull}) {
    const RootMotionSplit split = SplitRootMotion(walk.clip, mode);
    ASSERT_EQ(split.track.frame_count, walk.clip.frame_count);
    ASSERT_EQ(split.track.skeleton->joint_count(), 1);
    double moved = 0.0;
    for (int f = 0; f < walk.clip.frame_count; ++f) {
      const TransformT<double> source = RootAt(walk.clip, f), track = RootAt(split.track, f), in_place = RootAt(split.in_place, f);
      const TransformT<double> back = Compose(track, in_place);
      ASSERT_LT(glm::length(back.translation - source.translation), 1e-5) << f;
      ASSERT_GT(std::fabs(glm::dot(back.rotation, source.rotation)), 1.0 - 1e-9) << f;
      const glm::dvec3 ground(in_place.translation.x, 0.0, in_place.translation.z);
      if (mode == RootMotionMode::kPlanar) ASSERT_LT(glm::length(ground), 1e-5) << "the in-place root left the origin at " << f;
      moved = std::max(moved, glm::length(track.translation - RootAt(split.track, 0).translation));
    }
    EXPECT_GT(moved, 1.5) << "the track holds the walk's displacement";
    for (int c = 0; c < walk.clip.channel_count(); ++c)
      if (walk.clip.skeleton->channels[c].joint != 0)
        for (int f = 0; f < walk.clip.frame_count; ++f) ASSERT_EQ(split.in_place.channel(c)[f], walk.clip.channel(c)[f]);
  }
}

struct BakedRootMotion {
  WaveletClipFile file;
  RootMotionTrack track;
  SamplingContext context;
  AnnotatedBakeResult bake;
  Transform Delta(float from, float to, bool loop) {
    Transform out;
    RootMotionJob job;
    job.track = &track;
    job.from = from;
    job.to = to;
    job.loop = loop;
    job.context = &context;
    job.output = &out;
    EXPECT_TRUE(job.Run());
    return out;
  }
};

std::unique_ptr<BakedRootMotion> BakeWithRootMotion(const Clip& clip, RootMotionMode mode, ClipCoding coding = ClipCoding::kResident) {
  auto b = std::make_unique<BakedRootMotion>();
  AnnotationOptions options;
  options.root_motion = mode;
  b->bake = BakeAnnotatedClip(clip, FixedSettings(coding), options);
  b->file = LoadBaked(b->bake.result.bytes);
  EXPECT_EQ(b->track.Bind(b->file.clip()), "");
  b->context.Reserve(b->track.clip());
  return b;
}

TEST(RootMotion, DeltasComposeAcrossTheLoopPointAndBackwardIsTheInverse) {
  const ImportedClip walk = Walk(240);
  auto b = BakeWithRootMotion(walk.clip, RootMotionMode::kPlanar);
  const float d = b->track.duration();
  const Transform cycle = b->Delta(0.0f, d, true);
  EXPECT_GT(glm::length(cycle.translation), 1.5f);
  // Two loops are the cycle twice; any span is the product of its parts, also over the loop point.
  ExpectNear(b->Delta(0.0f, 2.0f * d, true), Compose(cycle, cycle), 1e-4f, "two loops");
  for (const float a : {0.1f * d, 0.7f * d, 0.95f * d}) {
    for (const float span : {0.2f * d, 1.3f * d}) {
      const float c = a + span, m = a + 0.5f * span;
      ExpectNear(b->Delta(a, c, true), Compose(b->Delta(a, m, true), b->Delta(m, c, true)), 1e-4f, "composition");
      ExpectNear(Compose(b->Delta(a, c, true), b->Delta(c, a, true)), Transform{}, 1e-4f, "backward");
    }
  }
  // A whole loop from any phase turns as far as the cycle does.
  EXPECT_NEAR(std::fabs(b->Delta(0.4f * d, 1.4f * d, true).rotation.w), std::fabs(cycle.rotation.w), 1e-5f);
  // Without loop, times clamp: past the end nothing more happens.
  ExpectNear(b->Delta(0.0f, 3.0f * d, false), cycle, 1e-5f, "clamped");
}

TEST(RootMotion, TheInPlaceClipPlusAccumulatedDeltasReproducesTheSourceWithinTheCodecError) {
  const ImportedClip walk = Walk(240);
  for (const ClipCoding coding : {ClipCoding::kResident, ClipCoding::kRange}) {
    auto b = BakeWithRootMotion(walk.clip, RootMotionMode::kPlanar, coding);
    const WaveletClip& clip = b->file.clip();
    ASSERT_FALSE(clip.annotations().root_motion_clip().empty());
    SamplingContext context(clip);
    std::vector<Transform> pose(static_cast<std::size_t>(clip.joint_count()));
    // The character starts where the source's root motion starts, and moves by per-frame deltas.
    const TransformT<double> start = RootAt(SplitRootMotion(walk.clip, RootMotionMode::kPlanar).track, 0);
    Transform world{glm::quat(start.rotation), glm::vec3(start.translation), glm::vec3(1.0f)};
    double worst_cm = 0.0;
    for (int f = 0; f < walk.clip.frame_count; ++f) {
      const float t = static_cast<float>(f / walk.clip.sample_rate);
      if (f > 0) world = Compose(world, b->Delta(static_cast<float>((f - 1) / walk.clip.sample_rate), t, true));
      SamplingJob job;
      job.clip = &clip;
      job.skeleton = walk.clip.skeleton.get();
      job.time = t;
      job.context = &context;
      job.output = pose;
      ASSERT_TRUE(job.Run());
      const glm::vec3 root = Compose(world, pose[0]).translation;
      worst_cm = std::max(worst_cm, 100.0 * glm::length(glm::dvec3(root) - RootAt(walk.clip, f).translation));
    }
    // 0.01 cm per clip, accumulated over 239 deltas in float.
    EXPECT_LT(worst_cm, 0.1) << (coding == ClipCoding::kRange ? "range" : "resident");
  }
}

TEST(RootMotion, BlendedDeltasFollowTheWeights) {
  Transform a, b;
  a.translation = {1.0f, 0.0f, 0.0f};
  b.translation = {0.0f, 0.0f, 2.0f};
  b.rotation = glm::angleAxis(0.4f, glm::vec3(0, 1, 0));
  const Transform deltas[] = {a, b};
  const float quarter[] = {3.0f, 1.0f};
  const Transform q = BlendRootMotion(deltas, quarter);
  EXPECT_NEAR(q.translation.x, 0.75f, 1e-6f);
  EXPECT_NEAR(q.translation.z, 0.5f, 1e-6f);
  EXPECT_NEAR(2.0f * std::acos(q.rotation.w), 0.1f, 2e-3f);  // a quarter of the turn
  const float only_b[] = {0.0f, 1.0f};
  ExpectNear(BlendRootMotion(deltas, only_b), b, 1e-6f, "one clip");
  const float none[] = {0.0f, 0.0f};
  ExpectNear(BlendRootMotion(deltas, none), Transform{}, 1e-6f, "no weight");
}

// A clip with the given events, baked in `coding`.
WaveletClipFile WithEvents(const Clip& clip, const std::vector<AnnotatedEvent>& events, ClipCoding coding) {
  AnnotationOptions options;
  options.events = events;
  return LoadBaked(BakeAnnotatedClip(clip, FixedSettings(coding), options).result.bytes);
}

TEST(ClipEvents, SurviveEveryCodingAndAreCrossedForwardBackwardAndOverTheLoop) {
  const ImportedClip walk = Walk(121);  // 1 s at 120 Hz
  const std::vector<AnnotatedEvent> events = {{0.75, "land", ClipEventKind::kEvent}, {0.25, "step", ClipEventKind::kEvent},
                                              {1.0, "end", ClipEventKind::kEvent}, {0.0, "start", ClipEventKind::kEvent}};
  for (const ClipCoding coding : {ClipCoding::kResident, ClipCoding::kPacked, ClipCoding::kRange}) {
    const WaveletClipFile file = WithEvents(walk.clip, events, coding);
    const WaveletClip& clip = file.clip();
    ASSERT_EQ(clip.annotations().event_count(), 4);
    EXPECT_EQ(clip.annotations().event(0).name, "start");
    EXPECT_EQ(clip.annotations().event(1).name, "step");
    EXPECT_EQ(clip.annotations().event(3).name, "end");
    ClipEvent out[8];
    const auto names = [&](int n) {
      std::string s;
      for (int i = 0; i < std::min(n, 8); ++i) s += std::string(out[i].name) + " ";
      return s;
    };
    EXPECT_EQ(names(EventsCrossed(clip, 0.2f, 0.8f, false, out)), "step land ");
    EXPECT_EQ(names(EventsCrossed(clip, 0.8f, 0.2f, false, out)), "land step ");
    EXPECT_EQ(names(EventsCrossed(clip, 0.7f, 1.3f, true, out)), "land end start step ");
    EXPECT_EQ(names(EventsCrossed(clip, 1.3f, 0.7f, true, out)), "step start end land ");
    EXPECT_EQ(names(EventsCrossed(clip, 0.7f, 5.0f, false, out)), "land end ");
    EXPECT_EQ(EventsCrossed(clip, 0.3f, 0.3f, true, out), 0);
    EXPECT_EQ(EventsCrossed(clip, 0.0f, 10.0f, true, std::span<ClipEvent>(out, 2)), 3) << "a short buffer is reported";
  }
}

TEST(ClipEvents, ACorruptSectionIsRefusedWithItsField) {
  const ImportedClip walk = Walk(60);
  BakeSettings s = FixedSettings(ClipCoding::kPacked);
  s.annotation_section = WriteAnnotationSection({{0.25, "step", ClipEventKind::kEvent}}, walk.clip.frame_count,
                                                static_cast<float>(walk.clip.sample_rate), "");
  const std::string bytes = BakeWaveletClip(walk.clip, s).bytes;
  ASSERT_EQ(LoadBaked(bytes).clip().annotations().event_count(), 1);
  // Behind a valid checksum: an event after the clip's end.
  wclip::Header h;
  std::memcpy(&h, bytes.data(), sizeof h);
  std::string bad = bytes;
  const float late = 10.0f;
  std::memcpy(bad.data() + h.annotation_offset + sizeof(wclip::AnnotationHeader), &late, 4);
  h.content_id = 0, h.checksum = 0;
  std::memcpy(bad.data(), &h, sizeof h);
  h.checksum = Crc32(reinterpret_cast<const std::uint8_t*>(bad.data()) + 16, bad.size() - 16);
  std::memcpy(bad.data(), &h, sizeof h);
  WaveletClipFile file;
  const std::string e = file.Assign({reinterpret_cast<const std::byte*>(bad.data()), bad.size()}, "x.wclip");
  EXPECT_NE(e.find("event 0: time is not in"), std::string::npos) << e;
  EXPECT_THROW(WriteAnnotationSection({{2.0, "late", ClipEventKind::kEvent}}, 60, 120.0f, ""), Error);
  EXPECT_THROW(WriteAnnotationSection({{0.1, "", ClipEventKind::kEvent}}, 60, 120.0f, ""), Error);
}

TEST(ClipEvents, EveryTruncationAndFlippedByteOfAnAnnotatedClipIsRefused) {
  const ImportedClip walk = Walk(40);
  AnnotationOptions options;
  options.root_motion = RootMotionMode::kPlanar;
  options.events = {{0.1, "step", ClipEventKind::kSyncMarker}};
  const std::string bytes = BakeAnnotatedClip(walk.clip, FixedSettings(ClipCoding::kResident, 0.05), options).result.bytes;
  for (std::size_t n = 0; n < bytes.size(); n += 7) {
    WaveletClipFile file;
    ASSERT_NE(file.Assign({reinterpret_cast<const std::byte*>(bytes.data()), n}, "x"), "") << n;
  }
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::string bad = bytes;
    bad[i] = static_cast<char>(bad[i] ^ 0x10);
    WaveletClipFile file;
    ASSERT_NE(file.Assign({reinterpret_cast<const std::byte*>(bad.data()), bad.size()}, "x"), "") << "flipped byte " << i;
  }
}

TEST(ClipEvents, TheEventsFileIsReadAndItsErrorsNameThePlace) {
  const std::vector<AnnotatedEvent> events =
      ParseEventsJson(R"({"events": [{"time": 0.5, "name": "footstep"}, {"time": 0.25, "name": "foot_down_l", "kind": "sync"}]})", "e.json");
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].name, "footstep");
  EXPECT_EQ(events[0].kind, ClipEventKind::kEvent);
  EXPECT_EQ(events[1].kind, ClipEventKind::kSyncMarker);
  EXPECT_DOUBLE_EQ(events[1].time, 0.25);
  const auto error = [](const char* text) {
    try {
      ParseEventsJson(text, "e.json");
    } catch (const ImportError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("[1, 2").find("e.json: not valid JSON"), std::string::npos);
  EXPECT_NE(error(R"({"event": []})").find("an \"events\" array"), std::string::npos);
  EXPECT_NE(error(R"({"events": [{"time": -1, "name": "a"}]})").find("e.json:events[0].time:"), std::string::npos);
  EXPECT_NE(error(R"({"events": [{"time": 1, "name": ""}]})").find("events[0].name"), std::string::npos);
  EXPECT_NE(error(R"({"events": [{"time": 1, "name": "a"}, {"time": 1, "name": "b", "kind": "loud"}]})").find("events[1].kind"),
            std::string::npos);
}

// A looping clip with sync markers at the given fractions of its cycle.
WaveletClipFile Cycle(int frames, const std::vector<std::pair<double, const char*>>& markers) {
  const ImportedClip walk = Walk(frames);
  std::vector<AnnotatedEvent> events;
  const double duration = (frames - 1) / walk.clip.sample_rate;
  for (const auto& [fraction, name] : markers) events.push_back({fraction * duration, name, ClipEventKind::kSyncMarker});
  return WithEvents(walk.clip, events, ClipCoding::kResident);
}

TEST(SyncGroup, TwoClipsOfDifferentLengthsStayPhaseLockedOver1000Frames) {
  // A walk of 1.1 s and a jog of 0.7 s, each landing left at 10 % and right at 60 % of its cycle.
  const WaveletClipFile walk = Cycle(133, {{0.1, "foot_down_l"}, {0.6, "foot_down_r"}});
  const WaveletClipFile jog = Cycle(85, {{0.1, "foot_down_l"}, {0.6, "foot_down_r"}});
  const float dw = walk.clip().duration(), dj = jog.clip().duration();
  float leader = 0.0f, follower = 0.3f;  // the follower starts out of step
  double worst = 0.0;
  for (int frame = 0; frame < 1000; ++frame) {
    leader = std::fmod(leader + 1.0f / 60.0f, dw);
    follower = SyncedTime(walk.clip(), leader, jog.clip(), follower);
    const double phase_leader = leader / dw, phase_follower = follower / dj;
    double gap = std::fabs(phase_leader - phase_follower);
    gap = std::min(gap, 1.0 - gap);
    worst = std::max(worst, gap);
    const SyncPosition a = SyncPositionAt(walk.clip(), leader), b = SyncPositionAt(jog.clip(), follower);
    ASSERT_EQ(a.marker, b.marker) << frame;
  }
  EXPECT_LT(worst, 1e-3) << "the jog's phase follows the walk's";
  // Markers that pair nothing leave the follower where it was.
  const WaveletClipFile other = Cycle(85, {{0.2, "hit"}});
  EXPECT_EQ(SyncedTime(walk.clip(), 0.5f, other.clip(), 0.25f), 0.25f);
}

TEST(SyncGroup, FootDownMarkersAreFoundAtEachLanding) {
  // A foot that lands at frames 20 and 80 of 120 and lifts 30 frames later.
  const ImportedClip walk = Walk(120);
  Clip clip = walk.clip;
  const std::vector<int> feet = DetectFeet(*clip.skeleton);
  ASSERT_EQ(feet.size(), 2u);
  // The pose of frame 0 held still, the body lifted 30 cm except in [20, 50)
  // and [80, 110): the feet are down (low and still) only there.
  for (int c = 0; c < clip.skeleton->channel_count(); ++c) {
    const bool lift = clip.skeleton->channels[c].joint == 0 && clip.skeleton->channels[c].type == ChannelType::kTranslationY;
    const float rest = clip.channel(c)[0];
    for (int f = 0; f < clip.frame_count; ++f) {
      const bool down = (f >= 20 && f < 50) || (f >= 80 && f < 110);
      clip.channel(c)[f] = lift && !down ? rest + 0.3f : rest;
    }
  }
  const std::vector<AnnotatedEvent> markers = DetectFootDownMarkers(clip, {feet[0]});
  ASSERT_EQ(markers.size(), 2u);
  EXPECT_NEAR(markers[0].time, 20 / clip.sample_rate, 1e-9);
  EXPECT_NEAR(markers[1].time, 80 / clip.sample_rate, 1e-9);
  EXPECT_EQ(clip.skeleton->joints[feet[0]].name, "LeftFoot");
  EXPECT_EQ(markers[0].name, "foot_down_l");
  EXPECT_EQ(markers[0].kind, ClipEventKind::kSyncMarker);
}

}  // namespace
}  // namespace wavanim
