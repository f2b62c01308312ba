// Blending semantics, masks, partial local-to-model and skinning matrices.
#include <gtest/gtest.h>

#include <cmath>

#include "wavanim/bake/synthetic_walk.h"
#include "wavanim/runtime/blending_job.h"
#include "wavanim/runtime/joint_mask.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/local_to_model.h"

namespace wavanim {
namespace {

struct Poses {
  ImportedClip walk = MakeSyntheticWalk();
  const Skeleton& skeleton() const { return *walk.clip.skeleton; }
  std::vector<Transform> Frame(int f) const {
    std::vector<Transform> x(skeleton().joint_count());
    ClipFrameLocalPose<float>(walk.clip, f, x);
    return x;
  }
};

float RotationDistance(const glm::quat& a, const glm::quat& b) { return 1.0f - std::abs(glm::dot(a, b)); }

TEST(Blending, NormalisedWeightsAndPerJointMasks) {
  const Poses p;
  const int n = p.skeleton().joint_count();
  const auto a = p.Frame(10), b = p.Frame(70);
  std::vector<Transform> rest(n), out(n);
  RestPose(p.skeleton(), rest);
  // Equal weights: the translation is the mean, the rotation the normalised sum.
  BlendLayer layers[2] = {{a, 1.0f, {}}, {b, 1.0f, {}}};
  BlendingJob job;
  job.layers = layers;
  job.rest_pose = rest;
  job.output = out;
  ASSERT_TRUE(job.Run());
  for (int j = 0; j < n; ++j) {
    EXPECT_NEAR(glm::length(out[j].translation - 0.5f * (a[j].translation + b[j].translation)), 0.0f, 1e-5f);
    const glm::quat qb = glm::dot(a[j].rotation, b[j].rotation) < 0 ? -b[j].rotation : b[j].rotation;
    EXPECT_LT(RotationDistance(out[j].rotation, glm::normalize(a[j].rotation + qb)), 1e-6f);
  }
  // Weights 3:1 scale-invariant: 6:2 gives the same pose.
  layers[0].weight = 3, layers[1].weight = 1;
  std::vector<Transform> first(out);
  ASSERT_TRUE(job.Run());
  first = out;
  layers[0].weight = 6, layers[1].weight = 2;
  ASSERT_TRUE(job.Run());
  for (int j = 0; j < n; ++j) EXPECT_LT(RotationDistance(out[j].rotation, first[j].rotation), 1e-6f);
  // A per-joint mask: legs from b only, the rest from a.
  std::vector<float> legs(n, 0.0f), not_legs(n, 1.0f);
  ASSERT_TRUE(SetSubtreeWeight(p.skeleton(), "LeftUpLeg", 1.0f, legs));
  ASSERT_TRUE(SetSubtreeWeight(p.skeleton(), "LeftUpLeg", 0.0f, not_legs));
  EXPECT_FALSE(SetSubtreeWeight(p.skeleton(), "NoSuchJoint", 1.0f, legs));
  layers[0] = {a, 1.0f, not_legs};
  layers[1] = {b, 1.0f, legs};
  ASSERT_TRUE(job.Run());
  const int knee = p.skeleton().FindJoint("LeftLeg"), head = p.skeleton().FindJoint("Head");
  EXPECT_LT(RotationDistance(out[knee].rotation, b[knee].rotation), 1e-6f);
  EXPECT_LT(RotationDistance(out[head].rotation, a[head].rotation), 1e-6f);
}

TEST(Blending, BelowTheThresholdTheRestPoseFillsIn) {
  const Poses p;
  const int n = p.skeleton().joint_count();
  const auto a = p.Frame(10);
  std::vector<Transform> rest(n), out(n);
  RestPose(p.skeleton(), rest);
  BlendLayer layer{a, 0.0f, {}};
  BlendingJob job;
  job.layers = {&layer, 1};
  job.rest_pose = rest;
  job.output = out;
  ASSERT_TRUE(job.Run());
  for (int j = 0; j < n; ++j) EXPECT_LT(RotationDistance(out[j].rotation, rest[j].rotation), 1e-6f);
  layer.weight = 0.05f;  // half of the default threshold: half rest, half layer
  ASSERT_TRUE(job.Run());
  for (int j = 0; j < n; ++j) EXPECT_NEAR(glm::length(out[j].translation - 0.5f * (a[j].translation + rest[j].translation)), 0.0f, 1e-5f);
}

TEST(Blending, OverrideNeedsNoInverseMaskAndAdditiveRestoresThePose) {
  const Poses p;
  const int n = p.skeleton().joint_count();
  const auto a = p.Frame(10), b = p.Frame(70), c = p.Frame(130);
  std::vector<Transform> rest(n), out(n);
  RestPose(p.skeleton(), rest);
  std::vector<float> upper(n, 0.0f);
  ASSERT_TRUE(SetSubtreeWeight(p.skeleton(), "Spine", 1.0f, upper));
  const BlendLayer base{a, 1.0f, {}};
  const BlendLayer overlay{b, 1.0f, upper};
  BlendingJob job;
  job.layers = {&base, 1};
  job.override_layers = {&overlay, 1};
  job.rest_pose = rest;
  job.output = out;
  ASSERT_TRUE(job.Run());
  for (int j = 0; j < n; ++j) {
    const auto& expected = upper[j] > 0 ? b[j] : a[j];
    EXPECT_LT(RotationDistance(out[j].rotation, expected.rotation), 1e-6f) << j;
  }
  // Additive: delta = c - a applied to a with weight 1 gives c; weight 0 gives a.
  std::vector<Transform> delta(n);
  MakeAdditiveDelta(c, a, delta);
  const BlendLayer additive{delta, 1.0f, {}};
  job.override_layers = {};
  job.additive_layers = {&additive, 1};
  ASSERT_TRUE(job.Run());
  for (int j = 0; j < n; ++j) {
    EXPECT_LT(RotationDistance(out[j].rotation, c[j].rotation), 1e-5f) << j;
    EXPECT_NEAR(glm::length(out[j].translation - c[j].translation), 0.0f, 1e-5f);
  }
  // Validate: a layer shorter than the output is refused.
  const BlendLayer short_layer{std::span<const Transform>(a).first(3), 1.0f, {}};
  job.layers = {&short_layer, 1};
  EXPECT_FALSE(job.Validate());
}

TEST(LocalToModel, PartialUpdateFromAJointEqualsAFullPass) {
  const Poses p;
  const int n = p.skeleton().joint_count();
  auto local = p.Frame(33);
  std::vector<glm::mat4> full(n), partial(n);
  LocalToModel<float>(p.skeleton(), local, partial);
  const int hip = p.skeleton().FindJoint("RightUpLeg");
  local[hip].rotation = glm::normalize(local[hip].rotation * glm::quat(0.9f, 0.3f, 0.1f, 0.0f));
  LocalToModel<float>(p.skeleton(), local, full);
  LocalToModelFrom<float>(p.skeleton(), hip, local, partial);
  for (int j = 0; j < n; ++j)
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(glm::length(full[j][c] - partial[j][c]), 0.0f, 1e-6f) << j;
}

TEST(LocalToModel, SkinningMatricesAreIdentityAtTheBindPose) {
  const Poses p;
  const int n = p.skeleton().joint_count();
  std::vector<Transform> rest(n);
  RestPose(p.skeleton(), rest);
  std::vector<glm::mat4> model(n), inverse_bind(n), skin(n);
  LocalToModel<float>(p.skeleton(), rest, model);
  std::vector<int> joints(n);
  for (int j = 0; j < n; ++j) inverse_bind[j] = glm::inverse(model[j]), joints[j] = j;
  SkinningMatrices(model, joints, inverse_bind, skin);
  for (int j = 0; j < n; ++j)
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(glm::length(skin[j][c] - glm::mat4(1.0f)[c]), 0.0f, 1e-5f);
}

TEST(JointMask, SamplingMaskCoversEveryNonZeroWeight) {
  const Poses p;
  const int n = p.skeleton().joint_count();
  std::vector<float> legs(n, 0.0f);
  SetSubtreeWeight(p.skeleton(), "LeftUpLeg", 1.0f, legs);
  std::vector<std::uint8_t> mask(n);
  const std::span<const float> sets[] = {legs};
  SamplingMaskFromWeights(sets, mask);
  for (int j = 0; j < n; ++j) EXPECT_EQ(mask[j] != 0, IsInSubtree(p.skeleton(), j, p.skeleton().FindJoint("LeftUpLeg")));
  const std::span<const float> with_full[] = {legs, {}};
  SamplingMaskFromWeights(with_full, mask);
  for (int j = 0; j < n; ++j) EXPECT_EQ(mask[j], 1);
}

}  // namespace
}  // namespace wavanim
