#include "wavanim/bake/codec/clip_signals.h"

#include <algorithm>
#include <cmath>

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

}  // namespace

ClipSignals SignalLayout(const Skeleton& skeleton) {
  ClipSignals out;
  out.rotation_source.assign(skeleton.joint_count(), wclip::RotationSource::kRest);
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    const JointChannelIndices& idx = skeleton.joint_channels(j);
    // ChannelType order is translation, Euler, quaternion, scale: the signal kinds come out sorted.
    for (int t = 0; t < kChannelTypeCount; ++t) {
      const auto type = static_cast<ChannelType>(t);
      if (idx[t] < 0) continue;
      if (type == ChannelType::kQuaternionX) {
        for (int a = 0; a < 3; ++a)
          out.signals.push_back({j, static_cast<SignalKind>(static_cast<int>(SignalKind::kRotationVectorX) + a), {}});
      }
      if (!IsQuaternion(type)) out.signals.push_back({j, KindOfChannel(type), {}});
    }
    if (skeleton.HasEulerRotation(j)) out.rotation_source[j] = wclip::RotationSource::kEuler;
    if (skeleton.HasQuaternionRotation(j)) out.rotation_source[j] = wclip::RotationSource::kRotationVector;
  }
  return out;
}

ClipSignals ExtractSignals(const Clip& clip) {
  const Skeleton& skeleton = *clip.skeleton;
  const int n = clip.frame_count;
  ClipSignals out = SignalLayout(skeleton);
  out.frame_count = n;
  for (std::size_t i = 0; i < out.signals.size(); ++i) {
    ClipSignal& s = out.signals[i];
    const JointChannelIndices& idx = skeleton.joint_channels(s.joint);
    const int k = static_cast<int>(s.kind);
    s.values.resize(n);
    if (k >= static_cast<int>(SignalKind::kRotationVectorX) && k <= static_cast<int>(SignalKind::kRotationVectorZ)) {
      if (k != static_cast<int>(SignalKind::kRotationVectorX)) continue;  // filled with x below
      const int qx = idx[static_cast<int>(ChannelType::kQuaternionX)];
      const int qy = idx[static_cast<int>(ChannelType::kQuaternionY)];
      const int qz = idx[static_cast<int>(ChannelType::kQuaternionZ)];
      const int qw = idx[static_cast<int>(ChannelType::kQuaternionW)];
      for (int a = 1; a < 3; ++a) out.signals[i + a].values.resize(n);
      glm::dquat previous(1, 0, 0, 0);
      for (int f = 0; f < n; ++f) {
        glm::dquat q(clip.value(qw, f), clip.value(qx, f), clip.value(qy, f), clip.value(qz, f));
        const double len = glm::length(q);
        q = len > 0 ? q / len : glm::dquat(1, 0, 0, 0);
        if (glm::dot(q, previous) < 0) q = -q;  // stay in the previous frame's hemisphere
        previous = q;
        // log with the angle in [0, 2 pi): continuous through a half turn.
        const glm::dvec3 xyz(q.x, q.y, q.z);
        const double sn = glm::length(xyz);
        const glm::dvec3 r = sn < 1e-12 ? 2.0 * xyz : xyz * (2.0 * std::atan2(sn, q.w) / sn);
        for (int a = 0; a < 3; ++a) out.signals[i + a].values[f] = r[a];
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

void SignalsToClip(const ClipSignals& signals, Clip* clip) {
  const Skeleton& skeleton = *clip->skeleton;
  const int n = clip->frame_count;
  for (std::size_t i = 0; i < signals.signals.size(); ++i) {
    const ClipSignal& s = signals.signals[i];
    const JointChannelIndices& idx = skeleton.joint_channels(s.joint);
    const int k = static_cast<int>(s.kind);
    if (k >= static_cast<int>(SignalKind::kRotationVectorX) && k <= static_cast<int>(SignalKind::kRotationVectorZ)) {
      if (k != static_cast<int>(SignalKind::kRotationVectorX)) continue;  // written with x
      for (int f = 0; f < n; ++f) {
        const glm::dvec3 r(s.values[f], signals.signals[i + 1].values[f], signals.signals[i + 2].values[f]);
        const double angle = glm::length(r);
        const double sc = angle < 1e-12 ? 0.5 : std::sin(0.5 * angle) / angle;
        const glm::dquat q(std::cos(0.5 * angle), sc * r.x, sc * r.y, sc * r.z);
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
