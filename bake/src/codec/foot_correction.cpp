#include "wavanim/bake/codec/foot_correction.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "wavanim/bake/codec/reference_decoder.h"
#include "wavanim/base/error.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/local_to_model.h"
#include "wavanim/runtime/two_bone_ik.h"
#include "wavanim/runtime/wavelet.h"

namespace wavanim {

namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool HasRotationChannels(const Skeleton& s, int j) { return s.HasEulerRotation(j) || s.HasQuaternionRotation(j); }


TransformT<double> ToDouble(const Transform& x) {
  return {glm::dquat(x.rotation), glm::dvec3(x.translation), glm::dvec3(x.scale)};
}

// Writes a local rotation back into a joint's channels (Euler near the previous frame's angles, or quaternion).
void WriteRotation(const Skeleton& s, int j, const glm::dquat& q, int frame, Clip* clip) {
  const JointChannelIndices& idx = s.joint_channels(j);
  if (s.HasQuaternionRotation(j)) {
    const double v[4] = {q.x, q.y, q.z, q.w};
    for (int c = 0; c < 4; ++c) clip->channel(idx[static_cast<int>(ChannelType::kQuaternionX) + c])[frame] = static_cast<float>(v[c]);
    return;
  }
  const Joint& joint = s.joints[j];
  const glm::dquat inner = glm::inverse(glm::dquat(joint.pre_rotation)) * q * glm::inverse(glm::dquat(joint.post_rotation));
  glm::dvec3 previous(0.0);
  for (int a = 0; a < 3; ++a) {
    const int c = idx[static_cast<int>(ChannelType::kEulerX) + a];
    if (c >= 0) previous[a] = clip->value(c, frame);
  }
  const glm::dvec3 e = QuatToEulerNear<double>(joint.rotation_order, inner, previous);
  for (int a = 0; a < 3; ++a) {
    const int c = idx[static_cast<int>(ChannelType::kEulerX) + a];
    if (c >= 0) clip->channel(c)[frame] = static_cast<float>(e[a]);
  }
}

}  // namespace

int RestPoseUpAxis(const Skeleton& s) {
  std::vector<TransformT<double>> local(s.joint_count());
  for (int j = 0; j < s.joint_count(); ++j) {
    local[j].rotation = glm::dquat(s.joints[j].rest.rotation);
    local[j].translation = glm::dvec3(s.joints[j].rest.translation);
    local[j].scale = glm::dvec3(s.joints[j].rest.scale);
  }
  std::vector<glm::dmat4> model(s.joint_count());
  LocalToModel<double>(s, local, model);
  // A humanoid's feet are below its root, whatever its arms do (a T-pose is
  // as wide as it is tall).
  if (const std::vector<int> feet = DetectFeet(s); !feet.empty()) {
    glm::dvec3 mean(0.0);
    for (const int f : feet) mean += glm::dvec3(model[f][3]) / static_cast<double>(feet.size());
    const glm::dvec3 d = glm::abs(glm::dvec3(model[0][3]) - mean);
    if (glm::length(d) > 0.0) return d.y >= d.x && d.y >= d.z ? 1 : d.z >= d.x ? 2 : 0;
  }
  glm::dvec3 lo(1e300), hi(-1e300);
  for (const auto& m : model) lo = glm::min(lo, glm::dvec3(m[3])), hi = glm::max(hi, glm::dvec3(m[3]));
  const glm::dvec3 extent = hi - lo;
  return extent.y >= extent.x && extent.y >= extent.z ? 1 : extent.z >= extent.x ? 2 : 0;
}

std::vector<int> DetectFeet(const Skeleton& skeleton) {
  static const char* kNames[] = {"leftfoot", "rightfoot", "lfoot", "rfoot", "mixamorig:leftfoot", "mixamorig:rightfoot",
                                 "foot_l", "foot_r", "foot.l", "foot.r", "l_foot", "r_foot", "left_foot", "right_foot"};
  std::vector<int> feet;
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    const std::string name = Lower(skeleton.joints[j].name);
    for (const char* k : kNames)
      if (name == k && CheckFootChain(skeleton, j).empty()) feet.push_back(j);
  }
  return feet;
}

std::string CheckFootChain(const Skeleton& skeleton, int foot) {
  const int knee = skeleton.joints[foot].parent;
  const int hip = knee >= 0 ? skeleton.joints[knee].parent : -1;
  if (hip < 0) return "foot " + skeleton.joints[foot].name + " has no knee and hip above it";
  if (!HasRotationChannels(skeleton, knee) || !HasRotationChannels(skeleton, hip))
    return "foot " + skeleton.joints[foot].name + ": its knee " + skeleton.joints[knee].name + " or hip " + skeleton.joints[hip].name +
           " has no rotation channels";
  return {};
}

std::vector<std::vector<double>> FootCorrectionSignals(const Clip& original, const Clip& decoded, const std::vector<int>& feet) {
  return FootCorrectionSignals(ComputeClipJointPositions(original), decoded, feet);
}

std::vector<std::vector<double>> FootCorrectionSignals(const std::vector<glm::dvec3>& p, const Clip& decoded, const std::vector<int>& feet) {
  const auto q = ComputeClipJointPositions(decoded);
  const int joints = decoded.skeleton->joint_count();
  std::vector<std::vector<double>> out(3 * feet.size(), std::vector<double>(decoded.frame_count));
  for (std::size_t f = 0; f < feet.size(); ++f)
    for (int t = 0; t < decoded.frame_count; ++t) {
      const glm::dvec3 d = p[static_cast<std::size_t>(t) * joints + feet[f]] - q[static_cast<std::size_t>(t) * joints + feet[f]];
      for (int a = 0; a < 3; ++a) out[3 * f + a][t] = d[a];
    }
  return out;
}

void ApplyFootCorrection(const WaveletClip& clip, Clip* decoded) {
  if (clip.feet().empty()) return;
  const Skeleton& s = *decoded->skeleton;
  const int n = decoded->frame_count;
  std::vector<double> scratch(n);
  std::vector<std::vector<double>> correction(3 * clip.feet().size());
  for (std::size_t f = 0; f < clip.feet().size(); ++f)
    for (int a = 0; a < 3; ++a) {
      const int index = static_cast<int>(clip.feet()[f].first_animated) + a;
      std::vector<double>& c = correction[3 * f + a];
      c = DequantisedCoefficients(clip, index);
      wavelet::Inverse<double>(c, scratch, clip.levels());
    }
  std::vector<Transform> local(s.joint_count());
  for (int t = 0; t < n; ++t) {
    ClipFrameLocalPose<float>(*decoded, t, local);
    for (std::size_t f = 0; f < clip.feet().size(); ++f) {
      const int foot = clip.feet()[f].joint, knee = s.joints[foot].parent, hip = s.joints[knee].parent;
      TransformT<double> parent;
      for (int j = s.joints[hip].parent; j >= 0; j = s.joints[j].parent) parent = Compose(ToDouble(local[j]), parent);
      TransformT<double> h = ToDouble(local[hip]), k = ToDouble(local[knee]);
      const TransformT<double> ft = ToDouble(local[foot]);
      const glm::dvec3 now = Compose(Compose(Compose(parent, h), k), ft).translation;
      const glm::dvec3 target = now + glm::dvec3(correction[3 * f][t], correction[3 * f + 1][t], correction[3 * f + 2][t]);
      TwoBoneIk<double>(parent, &h, &k, ft, target);
      WriteRotation(s, hip, h.rotation, t, decoded);
      WriteRotation(s, knee, k.rotation, t, decoded);
      local[hip].rotation = glm::quat(h.rotation);
      local[knee].rotation = glm::quat(k.rotation);
    }
  }
}

namespace {

// FootContactFrames from the clip's joint positions (ComputeClipJointPositions).
std::vector<std::vector<bool>> ContactFrames(const Clip& clip, const std::vector<glm::dvec3>& p, const std::vector<int>& feet,
                                             const FootContactOptions& options) {
  std::vector<std::vector<bool>> contact(feet.size(), std::vector<bool>(static_cast<std::size_t>(clip.frame_count), false));
  if (feet.empty() || clip.frame_count < 2) return contact;
  const int up = RestPoseUpAxis(*clip.skeleton), joints = clip.skeleton->joint_count(), n = clip.frame_count;
  for (std::size_t f = 0; f < feet.size(); ++f) {
    const int foot = feet[f];
    double lowest = 1e300;
    for (int t = 0; t < n; ++t) lowest = std::min(lowest, p[static_cast<std::size_t>(t) * joints + foot][up]);
    for (int t = 0; t < n; ++t) {
      const glm::dvec3 x = p[static_cast<std::size_t>(t) * joints + foot];
      const int u = t + 1 < n ? t + 1 : t - 1;
      const double speed = glm::length(p[static_cast<std::size_t>(u) * joints + foot] - x) * clip.sample_rate * 100.0;
      contact[f][static_cast<std::size_t>(t)] = (x[up] - lowest) * 100.0 <= options.height_cm && speed <= options.speed_cm_s;
    }
  }
  return contact;
}

}  // namespace

std::vector<std::vector<bool>> FootContactFrames(const Clip& clip, const std::vector<int>& feet, const FootContactOptions& options) {
  if (feet.empty() || clip.frame_count < 2) return ContactFrames(clip, {}, feet, options);
  return ContactFrames(clip, ComputeClipJointPositions(clip), feet, options);
}

FootContactReport MeasureFootContact(const Clip& original, const Clip& decoded, const std::vector<int>& feet, const FootContactOptions& options) {
  FootContactReport r;
  if (feet.empty() || original.frame_count < 2) return r;
  const int joints = original.skeleton->joint_count(), n = original.frame_count;
  const auto p = ComputeClipJointPositions(original), q = ComputeClipJointPositions(decoded);
  const std::vector<std::vector<bool>> contact = ContactFrames(original, p, feet, options);
  double sum = 0;
  for (std::size_t f = 0; f < feet.size(); ++f) {
    for (int t = 0; t < n; ++t) {
      if (!contact[f][static_cast<std::size_t>(t)]) continue;
      const std::size_t at = static_cast<std::size_t>(t) * joints + feet[f];
      const double e = glm::length(p[at] - q[at]) * 100.0;
      ++r.contact_frames;
      sum += e;
      r.max_error_cm = std::max(r.max_error_cm, e);
    }
  }
  r.mean_error_cm = r.contact_frames ? sum / r.contact_frames : 0.0;
  return r;
}

}  // namespace wavanim
