#include "wavanim/bake/codec/clip_signals.h"

#include <algorithm>
#include <cmath>

#include "wavanim/runtime/rotation.h"
#include "wavanim/runtime/signal_pose.h"

namespace wavanim {

using wclip::SignalKind;

namespace {

SignalKind KindOfChannel(ChannelType type) {
  const int axis = ChannelComponent(type);
  if (IsTranslation(type)) return static_cast<SignalKind>(static_cast<int>(SignalKind::kTranslationX) + axis);
  if (IsEuler(type)) return static_cast<SignalKind>(static_cast<int>(SignalKind::kEulerX) + axis);
  return static_cast<SignalKind>(static_cast<int>(SignalKind::kScaleX) + axis);
}

ChannelType ChannelOfSignal(SignalKind kind) {
  const int k = static_cast<int>(kind);
  if (k <= static_cast<int>(SignalKind::kTranslationZ)) return static_cast<ChannelType>(static_cast<int>(ChannelType::kTranslationX) + k);
  if (k <= static_cast<int>(SignalKind::kEulerZ)) return static_cast<ChannelType>(static_cast<int>(ChannelType::kEulerX) + k - 3);
  return static_cast<ChannelType>(static_cast<int>(ChannelType::kScaleX) + k - static_cast<int>(SignalKind::kScaleX));
}

bool Flagged(std::span<const std::uint8_t> flags, int j) { return j < static_cast<int>(flags.size()) && flags[j] != 0; }

// The continuous log map of a quaternion track: sign chosen in the previous
// frame's hemisphere, angle in [0, 2 pi), so the vector is continuous through a half turn.
template <typename QuatOfFrame>
void RotationVectorSignals(int n, QuatOfFrame quat_of_frame, ClipSignal* x, ClipSignal* y, ClipSignal* z) {
  x->values.resize(n), y->values.resize(n), z->values.resize(n);
  glm::dquat previous(1, 0, 0, 0);
  for (int f = 0; f < n; ++f) {
    glm::dquat q = quat_of_frame(f);
    const double len = glm::length(q);
    q = len > 0 ? q / len : glm::dquat(1, 0, 0, 0);
    if (glm::dot(q, previous) < 0) q = -q;
    previous = q;
    const glm::dvec3 xyz(q.x, q.y, q.z);
    const double sn = glm::length(xyz);
    const glm::dvec3 r = sn < 1e-12 ? 2.0 * xyz : xyz * (2.0 * std::atan2(sn, q.w) / sn);
    x->values[f] = r.x, y->values[f] = r.y, z->values[f] = r.z;
  }
}

glm::dquat RotationVectorQuat(const glm::dvec3& r) {
  const double angle = glm::length(r);
  const double sc = angle < 1e-12 ? 0.5 : std::sin(0.5 * angle) / angle;
  return glm::dquat(std::cos(0.5 * angle), sc * r.x, sc * r.y, sc * r.z);
}

}  // namespace

bool HasFullEulerRotation(const Skeleton& skeleton, int j) {
  const JointChannelIndices& idx = skeleton.joint_channels(j);
  return idx[static_cast<int>(ChannelType::kEulerX)] >= 0 && idx[static_cast<int>(ChannelType::kEulerY)] >= 0 &&
         idx[static_cast<int>(ChannelType::kEulerZ)] >= 0;
}

ClipSignals SignalLayout(const Skeleton& skeleton, std::span<const std::uint8_t> as_rotation_vector) {
  ClipSignals out;
  out.rotation_source.assign(skeleton.joint_count(), wclip::RotationSource::kRest);
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    const JointChannelIndices& idx = skeleton.joint_channels(j);
    const bool vector = Flagged(as_rotation_vector, j) && HasFullEulerRotation(skeleton, j);
    // ChannelType order is translation, Euler, quaternion, scale: the signal kinds come out sorted.
    for (int t = 0; t < kChannelTypeCount; ++t) {
      const auto type = static_cast<ChannelType>(t);
      if (idx[t] < 0) continue;
      if (type == ChannelType::kQuaternionX || (vector && type == ChannelType::kEulerX)) {
        for (int a = 0; a < 3; ++a)
          out.signals.push_back({j, static_cast<SignalKind>(static_cast<int>(SignalKind::kRotationVectorX) + a), {}});
      }
      if (!IsQuaternion(type) && !(vector && IsEuler(type))) out.signals.push_back({j, KindOfChannel(type), {}});
    }
    if (skeleton.HasEulerRotation(j)) out.rotation_source[j] = wclip::RotationSource::kEuler;
    if (skeleton.HasQuaternionRotation(j) || vector) out.rotation_source[j] = wclip::RotationSource::kRotationVector;
  }
  return out;
}

ClipSignals ExtractSignals(const Clip& clip, std::span<const std::uint8_t> as_rotation_vector) {
  const Skeleton& skeleton = *clip.skeleton;
  const int n = clip.frame_count;
  ClipSignals out = SignalLayout(skeleton, as_rotation_vector);
  out.frame_count = n;
  for (std::size_t i = 0; i < out.signals.size(); ++i) {
    ClipSignal& s = out.signals[i];
    const JointChannelIndices& idx = skeleton.joint_channels(s.joint);
    const int k = static_cast<int>(s.kind);
    s.values.resize(n);
    if (k >= static_cast<int>(SignalKind::kRotationVectorX) && k <= static_cast<int>(SignalKind::kRotationVectorZ)) {
      if (k != static_cast<int>(SignalKind::kRotationVectorX)) continue;  // filled with x below
      ClipSignal *x = &out.signals[i], *y = &out.signals[i + 1], *z = &out.signals[i + 2];
      if (skeleton.HasQuaternionRotation(s.joint)) {
        const int qx = idx[static_cast<int>(ChannelType::kQuaternionX)];
        const int qy = idx[static_cast<int>(ChannelType::kQuaternionY)];
        const int qz = idx[static_cast<int>(ChannelType::kQuaternionZ)];
        const int qw = idx[static_cast<int>(ChannelType::kQuaternionW)];
        RotationVectorSignals(n, [&](int f) { return glm::dquat(clip.value(qw, f), clip.value(qx, f), clip.value(qy, f), clip.value(qz, f)); }, x, y, z);
      } else {  // an Euler joint given as a rotation vector: its whole local rotation
        const Joint& joint = skeleton.joints[s.joint];
        const int ex = idx[static_cast<int>(ChannelType::kEulerX)], ey = idx[static_cast<int>(ChannelType::kEulerY)];
        const int ez = idx[static_cast<int>(ChannelType::kEulerZ)];
        const glm::dquat pre(joint.pre_rotation), post(joint.post_rotation);
        RotationVectorSignals(n, [&](int f) {
          const glm::dvec3 angles(clip.value(ex, f), clip.value(ey, f), clip.value(ez, f));
          return pre * EulerToQuat(joint.rotation_order, angles) * post;
        }, x, y, z);
      }
      continue;
    }
    const auto channel = clip.channel(idx[static_cast<int>(ChannelOfSignal(s.kind))]);
    s.values.assign(channel.begin(), channel.end());
    if (k >= static_cast<int>(SignalKind::kEulerX) && k <= static_cast<int>(SignalKind::kEulerZ)) {
      for (int f = 1; f < n; ++f) s.values[f] = UnwrapAngle(s.values[f], s.values[f - 1]);
    }
  }
  return out;
}

double DefaultSignalValue(const Skeleton& skeleton, int joint, SignalKind kind) {
  const Joint& j = skeleton.joints[joint];
  const int k = static_cast<int>(kind);
  if (k <= static_cast<int>(SignalKind::kTranslationZ)) return j.rest.translation[k];
  if (k <= static_cast<int>(SignalKind::kEulerZ)) return 0.0;
  if (k <= static_cast<int>(SignalKind::kRotationVectorZ)) return QuatToRotationVector(j.rest.rotation)[k - static_cast<int>(SignalKind::kRotationVectorX)];
  return j.rest.scale[k - static_cast<int>(SignalKind::kScaleX)];
}

void SignalsToClip(const ClipSignals& signals, Clip* clip, const ClipSignals* previous_signals, const Clip* previous_clip) {
  const Skeleton& skeleton = *clip->skeleton;
  const int n = clip->frame_count;
  // Signals i .. i + count - 1 are those of `previous_signals`: the same (joint, kind), the same values.
  auto unchanged = [&](std::size_t i, int count) {
    if (!previous_signals || previous_signals->signals.size() != signals.signals.size()) return false;
    for (std::size_t a = i; a < i + static_cast<std::size_t>(count); ++a) {
      const ClipSignal &s = signals.signals[a], &p = previous_signals->signals[a];
      if (s.joint != p.joint || s.kind != p.kind || s.values != p.values) return false;
    }
    return true;
  };
  for (std::size_t i = 0; i < signals.signals.size(); ++i) {
    const ClipSignal& s = signals.signals[i];
    const JointChannelIndices& idx = skeleton.joint_channels(s.joint);
    const int k = static_cast<int>(s.kind);
    if (k >= static_cast<int>(SignalKind::kRotationVectorX) && k <= static_cast<int>(SignalKind::kRotationVectorZ)) {
      if (k != static_cast<int>(SignalKind::kRotationVectorX)) continue;  // written with x
      if (!skeleton.HasQuaternionRotation(s.joint)) {  // back to the Euler channels, nearest the previous frame's angles
        if (unchanged(i, 3)) {
          for (int a = 0; a < 3; ++a) {
            const int c = idx[static_cast<int>(ChannelType::kEulerX) + a];
            const auto from = previous_clip->channel(c);
            std::copy(from.begin(), from.end(), clip->channel(c).begin());
          }
          continue;
        }
        const Joint& joint = skeleton.joints[s.joint];
        const glm::dquat pre_inverse = glm::inverse(glm::dquat(joint.pre_rotation)), post_inverse = glm::inverse(glm::dquat(joint.post_rotation));
        glm::dvec3 previous(0.0);
        for (int f = 0; f < n; ++f) {
          const glm::dquat q = RotationVectorQuat({s.values[f], signals.signals[i + 1].values[f], signals.signals[i + 2].values[f]});
          previous = QuatToEulerNear(joint.rotation_order, pre_inverse * q * post_inverse, previous);
          for (int a = 0; a < 3; ++a)
            clip->channel(idx[static_cast<int>(ChannelType::kEulerX) + a])[f] = static_cast<float>(UnwrapAngle(previous[a], 0.0));
        }
        continue;
      }
      for (int f = 0; f < n; ++f) {
        const glm::dquat q = RotationVectorQuat({s.values[f], signals.signals[i + 1].values[f], signals.signals[i + 2].values[f]});
        clip->channel(idx[static_cast<int>(ChannelType::kQuaternionX)])[f] = static_cast<float>(q.x);
        clip->channel(idx[static_cast<int>(ChannelType::kQuaternionY)])[f] = static_cast<float>(q.y);
        clip->channel(idx[static_cast<int>(ChannelType::kQuaternionZ)])[f] = static_cast<float>(q.z);
        clip->channel(idx[static_cast<int>(ChannelType::kQuaternionW)])[f] = static_cast<float>(q.w);
      }
      continue;
    }
    const bool euler = k >= static_cast<int>(SignalKind::kEulerX) && k <= static_cast<int>(SignalKind::kEulerZ);
    const auto channel = clip->channel(idx[static_cast<int>(ChannelOfSignal(s.kind))]);
    for (int f = 0; f < n; ++f) channel[f] = static_cast<float>(euler ? UnwrapAngle(s.values[f], 0.0) : s.values[f]);
  }
}

}  // namespace wavanim
