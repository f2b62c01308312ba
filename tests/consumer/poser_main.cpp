// A consumer of wavanim::pose_prior and wavanim::ik alone (no bake): trains a
// small prior on an arm's random poses, round-trips it through the .wprior
// format, and poses the arm so that its hand reaches a point with the
// shoulder pinned. Exits 0 only if both end within 1 mm of their targets.
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

#include <wavanim/ik/poser.h>
#include <wavanim/pose_prior/mfa_em.h>
#include <wavanim/pose_prior/prior_asset.h>
#include <wavanim/runtime/clip.h>

int main() {
  // root (free) -> shoulder (rz, rx) -> elbow (rz) -> hand, 30 cm bones (metres).
  auto skeleton = std::make_shared<wavanim::Skeleton>();
  skeleton->joints.resize(4);
  const char* names[] = {"root", "shoulder", "elbow", "hand"};
  for (int j = 0; j < 4; ++j) {
    skeleton->joints[j].name = names[j];
    skeleton->joints[j].parent = j - 1;
    if (j > 1) skeleton->joints[j].rest.translation = {0.3f, 0.0f, 0.0f};
  }
  using wavanim::ChannelType;
  for (ChannelType t : {ChannelType::kTranslationX, ChannelType::kTranslationY, ChannelType::kTranslationZ,
                        ChannelType::kEulerZ, ChannelType::kEulerX, ChannelType::kEulerY})
    skeleton->channels.push_back({0, t});
  skeleton->channels.push_back({1, ChannelType::kEulerZ});
  skeleton->channels.push_back({1, ChannelType::kEulerX});
  skeleton->channels.push_back({2, ChannelType::kEulerZ});
  if (!skeleton->Finalize().empty()) return 1;

  wavanim::Clip clip;
  clip.skeleton = skeleton;
  clip.sample_rate = 30.0;
  clip.Allocate(600);
  std::mt19937 random(7);
  std::uniform_real_distribution<float> angle(-1.2f, 1.2f);
  for (int f = 0; f < clip.frame_count; ++f)
    for (int c = 6; c < 9; ++c) clip.channel(c)[f] = angle(random);

  const wavanim::PoseSet set = wavanim::ExtractPoses({&clip});
  wavanim::EmOptions em;
  em.components = 3;
  em.factors = 1;
  em.max_iterations = 20;
  em.threads = 1;
  const wavanim::PriorAsset trained = wavanim::MakePriorAsset(set, wavanim::TrainMfa(set.poses, em).model);
  auto prior = std::make_shared<const wavanim::PriorAsset>(
      wavanim::ReadPriorAsset(wavanim::WritePriorAsset(trained), "arm.wprior"));

  wavanim::Poser poser(skeleton, prior);
  wavanim::Constraint reach;
  reach.a.joint = 3;
  reach.target = {0.3435, 0.4329, 0.0};  // shoulder rz 0.5, elbow rz 0.8: inside the poses' range
  wavanim::Constraint pin;  // the shoulder stays put, so the arm must bend
  pin.type = wavanim::ConstraintType::kFixed;
  pin.a.joint = 1;
  poser.SetConstraints({reach, pin});
  const std::vector<float> rest(static_cast<std::size_t>(skeleton->channel_count()), 0.0f);
  wavanim::PoserOptions options;
  options.weights.prior = 0.01;  // the prior picks among the poses that reach; it must not pull the hand off
  const wavanim::PoseSolution solution = poser.SolveCold(rest, options);
  std::printf("hand misses its target by %.4f mm after %d iterations\n", solution.max_point_residual_mm,
              solution.lm.iterations);
  return solution.max_point_residual_mm < 1.0 ? 0 : 1;
}
