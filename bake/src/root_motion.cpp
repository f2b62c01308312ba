#include "wavanim/bake/root_motion.h"

#include <cmath>
#include <numbers>
#include <vector>

#include "wavanim/bake/codec/foot_correction.h"
#include "wavanim/bake/pose_clip_writer.h"
#include "wavanim/base/error.h"
#include "wavanim/runtime/local_pose.h"

namespace wavanim {

RootMotionMode ParseRootMotionMode(const std::string& name) {
  if (name == "planar") return RootMotionMode::kPlanar;
  if (name == "full") return RootMotionMode::kFull;
  throw UsageError("--root-motion: '" + ElideForMessage(name, 40) + "' is not planar or full");
}

namespace {

constexpr ChannelType kTranslation[3] = {ChannelType::kTranslationX, ChannelType::kTranslationY, ChannelType::kTranslationZ};
constexpr ChannelType kEuler[3] = {ChannelType::kEulerX, ChannelType::kEulerY, ChannelType::kEulerZ};

// The angle of q's twist about the unit axis `up` (swing-twist decomposition), in (-pi, pi].
double TwistAngle(const glm::dquat& q, int up) {
  const double along = up == 0 ? q.x : up == 1 ? q.y : q.z;
  return 2.0 * std::atan2(along, q.w);
}

std::shared_ptr<Skeleton> TrackSkeleton(RootMotionMode mode, int up) {
  auto s = std::make_shared<Skeleton>();
  s->joints.resize(1);
  s->joints[0].name = "root_motion";
  for (int a = 0; a < 3; ++a)
    if (mode == RootMotionMode::kFull || a != up) s->channels.push_back({0, kTranslation[a]});
  if (mode == RootMotionMode::kPlanar) {
    s->channels.push_back({0, kEuler[up]});
  } else {
    for (ChannelType t : {ChannelType::kQuaternionX, ChannelType::kQuaternionY, ChannelType::kQuaternionZ, ChannelType::kQuaternionW})
      s->channels.push_back({0, t});
  }
  if (std::string e = s->Finalize(); !e.empty()) throw Error("root motion: " + e);
  return s;
}

}  // namespace

RootMotionSplit SplitRootMotion(const Clip& clip, RootMotionMode mode) {
  const Skeleton& s = *clip.skeleton;
  RootMotionSplit out;
  const int up = RestPoseUpAxis(s);
  out.up_axis = up;
  bool moves = false;
  for (const Channel& c : s.channels)
    if (c.joint == 0 && IsTranslation(c.type) && ChannelComponent(c.type) != up) moves = true;
  if (!moves) throw Error("root motion: the root joint '" + s.joints[0].name + "' has no translation channel on the ground plane");

  const int n = clip.frame_count;
  out.in_place = clip;
  out.track.skeleton = TrackSkeleton(mode, up);
  out.track.sample_rate = clip.sample_rate;
  out.track.Allocate(n);
  PoseClipWriter in_place_writer(&out.in_place), track_writer(&out.track);
  std::vector<TransformT<double>> local(static_cast<std::size_t>(s.joint_count()));
  double previous_heading = 0.0;
  for (int f = 0; f < n; ++f) {
    ClipFrameLocalPose<double>(clip, f, local);
    const TransformT<double> root = local[0];
    TransformT<double> track;
    if (mode == RootMotionMode::kFull) {
      track.rotation = root.rotation;
      track.translation = root.translation;
    } else {
      double heading = TwistAngle(root.rotation, up);
      if (f > 0) heading = previous_heading + std::remainder(heading - previous_heading, 2.0 * std::numbers::pi);  // unwrapped
      previous_heading = heading;
      glm::dvec3 axis(0.0);
      axis[up] = 1.0;
      track.rotation = glm::angleAxis(heading, axis);
      track.translation = root.translation;
      track.translation[up] = 0.0;
    }
    TransformT<double> inverse;
    inverse.rotation = glm::conjugate(track.rotation);
    inverse.translation = -(inverse.rotation * track.translation);
    local[0] = Compose(inverse, root);
    in_place_writer.Store(f, local);
    TransformT<double> one[1] = {track};
    track_writer.Store(f, one);
    if (mode == RootMotionMode::kPlanar) {  // the heading as the unwrapped angle, not the writer's nearest Euler
      for (int c = 0; c < out.track.skeleton->channel_count(); ++c)
        if (IsEuler(out.track.skeleton->channels[c].type)) out.track.channel(c)[f] = static_cast<float>(previous_heading);
    }
  }
  // Joints below the root keep their channels exactly (the writer re-derives them through rotations).
  for (int c = 0; c < s.channel_count(); ++c)
    if (s.channels[c].joint != 0)
      for (int f = 0; f < n; ++f) out.in_place.channel(c)[f] = clip.channel(c)[f];
  return out;
}

}  // namespace wavanim
