// The .wprior asset: a trained pose prior with its DOF layout and limits and
// the single-Gaussian baseline, in the binary format of docs/format.md#wprior.
// Written deterministically (the same model gives the same bytes); the reader
// validates every size, count and value and the CRC-32 before use.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "wavanim/pose_prior/baselines.h"
#include "wavanim/pose_prior/mfa.h"
#include "wavanim/pose_prior/pose_set.h"

namespace wavanim {

inline constexpr std::uint32_t kPriorFormatVersion = 1;

struct PriorAsset {
  PoseLayout layout;  // DOF names, types and limits (radians) for the poser
  MfaModel mfa;
  std::optional<GaussianPrior> gaussian;  // the baseline fitted to the same poses
  std::uint64_t training_poses = 0;
  // The skeleton it was trained on, as a .wclip skeleton section
  // (docs/format.md#skeleton-section; train-prior writes it), so that the
  // poser can serve another rig through retargeting; empty when absent. The
  // reader checks that it parses and has the prior's DOF layout.
  std::string skeleton_section;
};

// The training skeleton of an asset that holds one; false (and `out` untouched) without.
bool PriorSkeleton(const PriorAsset& asset, Skeleton* out);

// The asset for a model trained on `set`: its layout, with every DOF limited
// to the data's [percentile, 100 - percentile] range widened by `margin`
// radians (ASF limits where the layout has them), and no Gaussian baseline.
PriorAsset MakePriorAsset(const PoseSet& set, MfaModel mfa, double percentile = 0.5, double margin = 0.0);

std::string WritePriorAsset(const PriorAsset& asset);
void WritePriorAssetFile(const PriorAsset& asset, const std::string& path);  // atomic
// Throws ImportError("file", "byte N", what) on any problem.
PriorAsset ReadPriorAsset(std::string_view bytes, const std::string& file_name);
PriorAsset ReadPriorAssetFile(const std::string& path);

}  // namespace wavanim
