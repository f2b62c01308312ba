// AimIkJob (runtime/include/wavanim/runtime/aim_ik_job.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include <glm/gtc/quaternion.hpp>

#include "wavanim/runtime/aim_ik_job.h"
#include "wavanim/runtime/blending_job.h"
#include "wavanim/runtime/local_to_model.h"

namespace wavanim {
namespace {

// Hips -> Spine -> Neck -> Head, a side branch (LeftArm on Spine), and a leg (LeftUpLeg on Hips).
Skeleton UpperBody() {
  Skeleton s;
  auto add = [&](const char* name, int parent, glm::vec3 offset, glm::quat rotation = glm::quat(1, 0, 0, 0)) {
    Joint j;
    j.name = name;
    j.parent = parent;
    j.rest.translation = offset;
    j.rest.rotation = rotation;
    s.joints.push_back(j);
  };
  add("Hips", -1, {0, 1.0f, 0});
  add("Spine", 0, {0, 0.2f, 0}, glm::angleAxis(0.2f, glm::vec3(1, 0, 0)));
  add("Neck", 1, {0, 0.3f, 0.02f}, glm::angleAxis(-0.3f, glm::vec3(0, 1, 0)));
  add("Head", 2, {0, 0.1f, 0}, glm::angleAxis(0.1f, glm::vec3(0, 0, 1)));
  add("LeftArm", 1, {0.2f, 0.25f, 0});
  add("LeftUpLeg", 0, {0.1f, -0.05f, 0});
  EXPECT_EQ(s.Finalize(), "");
  return s;
}

struct Posed {
  Skeleton skeleton = UpperBody();
  std::vector<Transform> local;
  std::vector<glm::mat4> model;
  Posed() : local(skeleton.joint_count()), model(skeleton.joint_count()) {
    RestPose(skeleton, local);
    LocalToModel<float>(skeleton, local, model);
  }
};

const int kChain[] = {3, 2, 1};  // Head, Neck, Spine

// Where the ray of the job's settings points after it ran: the miss distance of the target from the ray.
float Miss(const AimIkJob& job) {
  const glm::mat4& eye = job.model[job.chain[0]];
  const glm::vec3 origin = glm::vec3(eye * glm::vec4(job.offset, 1.0f));
  const glm::vec3 d = glm::normalize(glm::mat3(eye) * job.forward);
  const glm::vec3 to = job.target - origin;
  return glm::length(to - d * glm::dot(to, d));
}

TEST(AimIk, TheLastJointAtWeightOneCompletesTheAim) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  for (int k = 0; k < 50; ++k) {
    Posed p;
    const float weights[] = {0.3f, 0.5f, 1.0f};
    AimIkJob job;
    job.skeleton = &p.skeleton;
    job.chain = kChain;
    job.weights = weights;
    // Look-at targets: at least 1 m from the head (see the header on nearer ones).
    do job.target = {u(rng), 1.5f + 0.3f * u(rng), u(rng)};
    while (glm::length(job.target - glm::vec3(p.model[3][3])) < 1.0f);
    job.local = p.local;
    job.model = p.model;
    ASSERT_TRUE(job.Run());
    EXPECT_LT(Miss(job), 1e-4f * glm::length(job.target)) << k;
    // The ray points at the target, not away from it.
    const glm::mat4& eye = p.model[3];
    EXPECT_GT(glm::dot(glm::mat3(eye) * job.forward, job.target - glm::vec3(eye[3])), 0.0f) << k;
    // The model matrices are those of the new pose.
    std::vector<glm::mat4> fresh(p.skeleton.joint_count());
    LocalToModel<float>(p.skeleton, p.local, fresh);
    for (int j = 0; j < p.skeleton.joint_count(); ++j)
      for (int c = 0; c < 4; ++c) EXPECT_LT(glm::length(fresh[j][c] - p.model[j][c]), 1e-5f) << j;
  }
}

TEST(AimIk, AnOffsetRayIsAimedTooAndJointsOutsideTheChainKeepTheirPose) {
  Posed p;
  const std::vector<Transform> before = p.local;
  const std::vector<glm::mat4> model_before = p.model;
  const float weights[] = {0.5f, 0.5f, 1.0f};
  AimIkJob job;
  job.skeleton = &p.skeleton;
  job.chain = kChain;
  job.weights = weights;
  job.offset = {0.0f, 0.08f, 0.1f};  // the eyes, in front of and above the head joint
  job.target = {2.0f, 1.8f, 4.0f};
  job.local = p.local;
  job.model = p.model;
  ASSERT_TRUE(job.Run());
  ASSERT_TRUE(job.Run());  // a second pass settles what the offset left
  EXPECT_LT(Miss(job), 2e-3f);
  // Hips and the leg are not in any chain joint's subtree: untouched, bit for bit.
  for (const int j : {0, 5}) {
    EXPECT_EQ(std::memcmp(&before[j], &p.local[j], sizeof(Transform)), 0) << j;
    EXPECT_EQ(std::memcmp(&model_before[j], &p.model[j], sizeof(glm::mat4)), 0) << j;
  }
  // The arm hangs from the turned spine: its local transform is unchanged.
  EXPECT_EQ(std::memcmp(&before[4], &p.local[4], sizeof(Transform)), 0);
}

TEST(AimIk, WeightsAndLimitsBoundEachJointsTurn) {
  Posed p;
  const std::vector<Transform> before = p.local;
  const float zero[] = {0.0f, 0.0f, 0.0f};
  AimIkJob job;
  job.skeleton = &p.skeleton;
  job.chain = kChain;
  job.weights = zero;
  job.target = {-3.0f, 0.5f, -2.0f};  // behind: a large turn
  job.local = p.local;
  job.model = p.model;
  ASSERT_TRUE(job.Run());
  EXPECT_EQ(std::memcmp(before.data(), p.local.data(), before.size() * sizeof(Transform)), 0);  // weight 0: nothing moves
  const float one[] = {1.0f, 1.0f, 1.0f}, limit[] = {0.2f, 0.1f, 0.3f};
  job.weights = one;
  job.max_angles = limit;
  ASSERT_TRUE(job.Run());
  for (int i = 0; i < 3; ++i) {
    const int j = kChain[i];
    const float angle = glm::angle(glm::inverse(before[j].rotation) * p.local[j].rotation);
    EXPECT_LE(std::min(angle, 2.0f * 3.14159265f - angle), limit[i] + 1e-4f) << j;
    EXPECT_GT(angle, 0.5f * limit[i]) << j;  // and they did turn
  }
}

TEST(AimIk, ValidateRefusesABrokenChain) {
  Posed p;
  const float weights[] = {1.0f, 1.0f, 1.0f};
  AimIkJob job;
  job.skeleton = &p.skeleton;
  job.weights = weights;
  job.local = p.local;
  job.model = p.model;
  job.target = {0, 1, 1};
  const int not_ancestors[] = {3, 4, 1};  // LeftArm is not above Head
  job.chain = not_ancestors;
  EXPECT_FALSE(job.Validate());
  const int good[] = {3, 2, 1};
  job.chain = good;
  EXPECT_TRUE(job.Validate());
  const float bad_weights[] = {1.0f, 1.5f, 1.0f};
  job.weights = bad_weights;
  EXPECT_FALSE(job.Validate());
  job.weights = weights;
  job.forward = glm::vec3(0.0f);
  EXPECT_FALSE(job.Validate());
  EXPECT_FALSE(job.Run());
}

}  // namespace
}  // namespace wavanim
