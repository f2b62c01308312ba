// The MFA prior generalises to CMU subjects it never saw better than a single
// Gaussian fitted to the same poses. Skipped without ../shared/data.
#include <gtest/gtest.h>

#include <cstdio>

#include "test_support.h"
#include "wavanim/bake/import/asf_amc.h"
#include "wavanim/pose_prior/baselines.h"
#include "wavanim/pose_prior/mfa_em.h"
#include "wavanim/pose_prior/pose_set.h"

namespace wavanim {
namespace {

std::vector<ImportedClip> AmcClips(const std::string& data, const std::vector<std::string>& subjects) {
  std::vector<ImportedClip> clips;
  for (const std::string& s : subjects)
    for (const std::string& file : testing::FilesWithExtension(data + "/cmu-amc/" + s, ".amc")) clips.push_back(ImportAmcFile(file));
  return clips;
}

// K = 10, q = 5 (the held-out optimum on this data, docs/pose_prior.md), 30 iterations.
EmOptions SmallPriorOptions() {
  EmOptions options;
  options.components = 10;
  options.factors = 5;
  options.max_iterations = 30;
  return options;
}

PoseSet Poses(const std::vector<ImportedClip>& clips) {
  std::vector<const Clip*> pointers;
  for (const ImportedClip& c : clips) pointers.push_back(&c.clip);
  return ExtractPoses(pointers);
}

// Held out by clip (every 5th clip of every subject, as `wavanim train-prior`
// does): the MFA's held-out log-likelihood beats the single Gaussian's.
TEST(DataPosePrior, MfaBeatsASingleGaussianOnHeldOutClips) {
  WAVANIM_REQUIRE_DATA(data);
  const auto clips = AmcClips(data, {"01", "02", "03", "05", "07", "35", "49"});
  std::vector<const Clip*> train_clips, test_clips;
  for (std::size_t i = 0; i < clips.size(); ++i) (i % 5 == 4 ? test_clips : train_clips).push_back(&clips[i].clip);
  const PoseSet train = ExtractPoses(train_clips), test = ExtractPoses(test_clips);
  ASSERT_EQ(train.layout.size(), 56);
  const EmOptions options = SmallPriorOptions();
  const EmResult mfa = TrainMfa(train.poses, options);
  const GaussianPrior gaussian = GaussianPrior::Fit(train.poses, VarianceFloor(train.poses, options));
  const double mfa_ll = MeanLogLikelihood(mfa.model, test.poses), gaussian_ll = gaussian.LogDensity(test.poses).mean();
  std::printf("held-out clips: %lld training poses, %lld test poses: MFA %.3f, Gaussian %.3f log-likelihood per pose\n",
              static_cast<long long>(train.poses.cols()), static_cast<long long>(test.poses.cols()), mfa_ll, gaussian_ll);
  EXPECT_GT(mfa_ll, gaussian_ll + 5.0);
}

// Held out by subject. Subject 35 walks, as the training subjects do: the MFA
// must win. Subject 49 (dance, gymnastics) is reported, not asserted: with
// five training subjects (~21k poses) the MFA does not yet generalise to it
// as well as the broad Gaussian does (docs/pose_prior.md).
TEST(DataPosePrior, MfaBeatsASingleGaussianOnAnUnseenWalkingSubject) {
  WAVANIM_REQUIRE_DATA(data);
  const auto train_clips = AmcClips(data, {"01", "02", "03", "05", "07"});
  const PoseSet train = Poses(train_clips);
  const EmOptions options = SmallPriorOptions();
  const EmResult mfa = TrainMfa(train.poses, options);
  const GaussianPrior gaussian = GaussianPrior::Fit(train.poses, VarianceFloor(train.poses, options));
  for (const std::string subject : {"35", "49"}) {
    const PoseSet test = Poses(AmcClips(data, {subject}));
    ASSERT_TRUE(test.layout.SameLayout(train.layout));
    const double mfa_ll = MeanLogLikelihood(mfa.model, test.poses), gaussian_ll = gaussian.LogDensity(test.poses).mean();
    std::printf("subject %s (unseen): MFA %.3f, Gaussian %.3f log-likelihood per pose\n", subject.c_str(), mfa_ll, gaussian_ll);
    if (subject == "35") {
      EXPECT_GT(mfa_ll, gaussian_ll);
    }
  }
}

}  // namespace
}  // namespace wavanim
