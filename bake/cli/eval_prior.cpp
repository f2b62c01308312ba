// wavanim eval-prior: how well a .wprior explains the poses of other clips.
#include <cstdio>

#include <nlohmann/json.hpp>

#include "arguments.h"
#include "commands.h"
#include "json_text.h"
#include "pose_inputs.h"
#include "wavanim/pose_prior/mfa_em.h"
#include "wavanim/pose_prior/prior_asset.h"

namespace wavanim::cli {

int EvalPrior(const std::vector<std::string>& argv) {
  std::set<std::string> valued = kImportOptionNames;
  valued.insert({"fps", "threads"});
  const Arguments args(argv, valued, {"json"});
  if (args.help()) {
    std::printf("usage: wavanim eval-prior P.wprior INPUTS... [--json] [--fps F]\n\n"
                "Mean log-likelihood per pose of the poses in INPUTS (files or folders, e.g. subjects the prior\n"
                "never saw) under the prior and under the single-Gaussian baseline stored with it. Clips whose\n"
                "pose layout differs from the prior's are skipped with a warning.\n\n%s",
                kImportOptionsHelp);
    return 0;
  }
  if (args.positional().size() < 2) throw UsageError("expected P.wprior and INPUTS");
  const PriorAsset prior = ReadPriorAssetFile(args.positional()[0]);
  PoseSetOptions pose_options;
  pose_options.sample_rate = args.number("fps", 30.0);
  const std::vector<std::string> files = CollectClipFiles({args.positional().begin() + 1, args.positional().end()});
  const PoseInputs inputs = LoadPoseInputs(files, ImportOptionsFrom(args), &prior.layout);
  for (const std::string& s : inputs.skipped) std::fprintf(stderr, "warning: skipped %s\n", s.c_str());
  std::vector<int> all(inputs.clips.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  const PoseSet set = ExtractPoses(ClipPointers(inputs.clips, all), pose_options);
  const int threads = static_cast<int>(args.number("threads", 0));
  const double mfa = MeanLogLikelihood(prior.mfa, set.poses, threads);
  nlohmann::ordered_json j;
  j["clips"] = inputs.clips.size();
  j["poses"] = set.poses.cols();
  j["dimension"] = set.layout.size();
  j["components"] = prior.mfa.component_count();
  j["factors"] = prior.mfa.factor_count();
  j["mfa_log_likelihood"] = mfa;
  if (prior.gaussian) j["gaussian_log_likelihood"] = prior.gaussian->LogDensity(set.poses).mean();
  if (args.flag("json")) {
    std::printf("%s\n", JsonText(j).c_str());
  } else {
    std::printf("%zu clips, %lld poses: log-likelihood per pose %.3f (MFA K=%d, q=%d)", inputs.clips.size(),
                static_cast<long long>(set.poses.cols()), mfa, prior.mfa.component_count(), prior.mfa.factor_count());
    if (prior.gaussian) std::printf(", %.3f (single Gaussian)", j["gaussian_log_likelihood"].get<double>());
    std::printf("\n");
  }
  return 0;
}

}  // namespace wavanim::cli
