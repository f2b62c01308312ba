// wavanim eval-prior: how well a .wprior explains the poses of other clips.
#include <algorithm>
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
                "pose layout differs from the prior's are skipped with a warning. One row per subject (the clips' folders)\n"
                "and one for all.\n\n%s",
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
  const int threads = static_cast<int>(args.number("threads", 0));
  // Per subject (the clips' folders: a person in CMU, HDM05, ACCAD), then all.
  std::vector<std::string> subjects;
  for (const std::string& s : inputs.subject_of_clip)
    if (std::find(subjects.begin(), subjects.end(), s) == subjects.end()) subjects.push_back(s);
  nlohmann::ordered_json j;
  j["components"] = prior.mfa.component_count();
  j["factors"] = prior.mfa.factor_count();
  j["dimension"] = prior.layout.size();
  auto score = [&](const std::vector<int>& which, nlohmann::ordered_json& row) {
    const PoseSet set = ExtractPoses(ClipPointers(inputs.clips, which), pose_options);
    row["clips"] = which.size();
    row["poses"] = set.poses.cols();
    row["mfa_log_likelihood"] = MeanLogLikelihood(prior.mfa, set.poses, threads);
    if (prior.gaussian) row["gaussian_log_likelihood"] = prior.gaussian->LogDensity(set.poses).mean();
  };
  auto print = [&](const std::string& name, const nlohmann::ordered_json& row) {
    std::printf("%-32s %6d %8lld %12.3f", name.c_str(), row["clips"].get<int>(), row["poses"].get<long long>(), row["mfa_log_likelihood"].get<double>());
    if (row.contains("gaussian_log_likelihood")) std::printf(" %12.3f", row["gaussian_log_likelihood"].get<double>());
    std::printf("\n");
  };
  if (!args.flag("json"))
    std::printf("log-likelihood per pose (MFA K=%d, q=%d; the single Gaussian stored with it)\n%-32s %6s %8s %12s %12s\n", prior.mfa.component_count(),
                prior.mfa.factor_count(), "subject", "clips", "poses", "MFA", "Gaussian");
  for (const std::string& subject : subjects) {
    std::vector<int> which;
    for (std::size_t i = 0; i < inputs.clips.size(); ++i)
      if (inputs.subject_of_clip[i] == subject) which.push_back(static_cast<int>(i));
    nlohmann::ordered_json row;
    row["subject"] = subject;
    score(which, row);
    if (!args.flag("json") && subjects.size() > 1) print(subject, row);
    j["subjects"].push_back(row);
  }
  std::vector<int> all(inputs.clips.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  nlohmann::ordered_json total;
  score(all, total);
  for (const auto& [key, value] : total.items()) j[key] = value;
  if (args.flag("json")) std::printf("%s\n", JsonText(j).c_str());
  else print("all", total);
  return 0;
}

}  // namespace wavanim::cli
