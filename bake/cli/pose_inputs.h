// Shared by train-prior and eval-prior: INPUTS (files or folders) -> clips of
// one pose layout -> pose sets.
#pragma once

#include <deque>
#include <string>
#include <vector>

#include "wavanim/bake/imported_clip.h"
#include "wavanim/pose_prior/pose_set.h"

namespace wavanim::cli {

// "a,b,,c" -> {"a", "b", "c"}: the folder lists of --train, --folds, --retarget.
std::vector<std::string> SplitList(const std::string& list);

// --folds: every folder but the one held out (index `held`), the training set of that fold.
std::vector<std::string> OtherFolds(const std::vector<std::string>& folds, std::size_t held);

// Files named directly, and every clip file (IsClipFileName) under named
// folders (sorted), one per name in a folder (walk.bvh beside walk.glb: the
// .bvh, with a warning).
std::vector<std::string> CollectClipFiles(const std::vector<std::string>& inputs);

struct PoseInputs {
  std::vector<std::string> files;      // the clips used, in order
  std::vector<ImportedClip> clips;     // all of one pose layout (retargeted ones: on `reference`)
  // Per clip: the joints its source measured (a retargeted clip's, see
  // MeasuredJoints in retarget.h); empty: all of them.
  std::vector<std::vector<bool>> measured_joints;
  std::vector<std::string> subject_of_clip;  // the folder each clip came from (a person, in CMU, HDM05, ACCAD)
  std::vector<std::string> skipped;    // files with another layout, with the reason
  std::shared_ptr<const Skeleton> reference;  // the skeleton of the layout (a clip's own)
  int retargeted = 0;
};

// What LoadPoseInputs does with a clip of another pose layout.
enum class OtherLayouts {
  kSkip,      // list it in `skipped` (test poses: their truth is on their own skeleton)
  kRetarget,  // play it on the reference skeleton (training poses from mixed sources)
};

// Imports `files`. The pose layout is `layout`, or else the skeleton of
// `skeleton_file` (a clip or an .asf), or else the layout of the most subjects
// (folders; most input seconds on a tie), so that the fewest people are
// retargeted; clips of another layout
// are skipped or retargeted onto a clip of the chosen layout's skeleton
// (docs/pose_prior.md#mixed-sources). A clip whose joints do not pair is skipped.
PoseInputs LoadPoseInputs(const std::vector<std::string>& files, const ImportOptions& options, const PoseLayout* layout,
                          OtherLayouts other = OtherLayouts::kSkip, const std::string& skeleton_file = {});

std::vector<const Clip*> ClipPointers(const std::vector<ImportedClip>& clips, const std::vector<int>& which);

// Training clips on one layout, each with the joints it measured and the
// subject it shows (retargeted and mirrored copies owned here).
struct TrainingClips {
  std::vector<const Clip*> clips;
  std::vector<std::vector<bool>> measured_joints;  // per clip; empty: all
  std::vector<std::string> subject_of_clip;
  std::deque<Clip> owned;
};

// The clips `which` of `inputs`.
TrainingClips SelectClips(const PoseInputs& inputs, const std::vector<int>& which);

// --mirror: the mirror image of each clip (docs/pose_prior.md#mirror), with
// its measured joints mirrored too. A clip whose skeleton is not left/right
// symmetric is left out with a warning.
void AddMirrorImages(TrainingClips& clips);

// --retarget: the clips of other skeletons (another naming convention, other
// proportions) imported once, then played on each training skeleton.
std::vector<ImportedClip> ImportRetargetSources(const std::vector<std::string>& files, const ImportOptions& options);

// Every clip of `sources` retargeted onto `target` (docs/retarget.md) and
// appended with its measured joints. A clip whose joints do not map is an
// error naming its file.
void AddRetargetedClips(const std::vector<ImportedClip>& sources, const std::shared_ptr<const Skeleton>& target, TrainingClips& clips);

// The pose vectors of the clips, with their unmeasured DOFs recorded, at
// most `cap_per_subject` per subject (0: all; docs/pose_prior.md#subjects).
PoseSet TrainingPoses(const TrainingClips& clips, const PoseSetOptions& options, int cap_per_subject);

// Poses per subject (a folder) that train-prior and eval-poser keep by default
// (docs/pose_prior.md#subjects).
inline constexpr int kDefaultSubjectCap = 3000;

// The MFA that train-prior and eval-poser train by default: ten components
// of ten factors and a background factor analyzer of weight 0.2, which beat
// a single Gaussian on held-out subjects where the paper's K = 70, q = 5
// does not (docs/pose_prior.md#defaults).
inline constexpr int kDefaultComponents = 10;
inline constexpr int kDefaultFactors = 10;
inline constexpr double kDefaultBackground = 0.2;

// The subject of a clip file: its folder's path.
std::string SubjectOfFile(const std::string& file);

}  // namespace wavanim::cli
