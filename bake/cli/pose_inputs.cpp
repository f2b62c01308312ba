#include "pose_inputs.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <set>

#include "wavanim/base/error.h"
#include "wavanim/bake/folder_walk.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/bake/retarget.h"
#include "wavanim/pose_prior/mirror.h"

namespace wavanim::cli {

std::vector<std::string> OtherFolds(const std::vector<std::string>& folds, std::size_t held) {
  std::vector<std::string> others;
  for (std::size_t g = 0; g < folds.size(); ++g)
    if (g != held) others.push_back(folds[g]);
  return others;
}

std::vector<std::string> SplitList(const std::string& list) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    if (comma > start) out.push_back(list.substr(start, comma - start));
    start = comma + 1;
  }
  return out;
}

std::vector<std::string> CollectClipFiles(const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  for (const std::string& input : inputs) {
    if (!fs::is_directory(input)) {
      files.push_back(input);
      continue;
    }
    // One clip exported twice (walk.bvh and walk.glb side by side) is one
    // clip: the first of a folder's files with one name (sorted: .amc, .bvh,
    // .dae, .fbx, .glb, .gltf) is kept.
    std::vector<std::string> found;
    std::set<std::string> stems;
    for (const fs::path& p : FilesUnder(input, IsClipFileName)) {
      std::string stem = (p.parent_path() / p.stem()).string();
      if (stem.ends_with(".acl")) stem.resize(stem.size() - 4);
      if (stems.insert(stem).second) found.push_back(p.string());
      else std::fprintf(stderr, "warning: skipped %s: another file of that name in its folder is read\n", p.string().c_str());
    }
    if (found.empty()) throw Error(input + ": no clip files (.amc, .bvh, .glb, .gltf, .fbx, .dae, .acl.sjson) in this folder");
    files.insert(files.end(), found.begin(), found.end());
  }
  return files;
}

std::string SubjectOfFile(const std::string& file) { return std::filesystem::path(file).parent_path().lexically_normal().string(); }

PoseInputs LoadPoseInputs(const std::vector<std::string>& files, const ImportOptions& options, const PoseLayout* layout, OtherLayouts other,
                          const std::string& skeleton_file) {
  struct Loaded {
    std::string file;
    ImportedClip clip;
    std::optional<PoseLayout> layout;
  };
  std::vector<Loaded> loaded;
  PoseInputs out;
  for (const std::string& file : files) {
    Loaded l{file, ImportClip(file, options), std::nullopt};
    try {
      l.layout = PoseLayout::FromSkeleton(*l.clip.clip.skeleton);
    } catch (const Error& e) {
      if (other == OtherLayouts::kSkip) {
        out.skipped.push_back(file + ": " + e.what());
        continue;
      }
    }
    loaded.push_back(std::move(l));
  }
  // The reference layout and skeleton.
  std::optional<PoseLayout> reference = layout ? std::optional<PoseLayout>(*layout) : std::nullopt;
  if (!reference && !skeleton_file.empty()) {
    const ImportedClip clip = ImportClip(skeleton_file, options);
    out.reference = clip.clip.skeleton;
    reference = PoseLayout::FromSkeleton(*out.reference);
  }
  if (!reference) {
    // The layout most subjects (folders) were recorded in, the most seconds
    // of input breaking a tie: one long-recorded person of another skeleton
    // does not make every other subject a retargeted one.
    struct Candidate {
      PoseLayout layout;
      std::vector<std::string> subjects;
      double seconds = 0.0;
    };
    std::vector<Candidate> candidates;
    for (const Loaded& l : loaded) {
      if (!l.layout) continue;
      auto it = std::find_if(candidates.begin(), candidates.end(), [&](const Candidate& c) { return c.layout.SameLayout(*l.layout); });
      if (it == candidates.end()) it = candidates.insert(candidates.end(), Candidate{*l.layout, {}, 0.0});
      const std::string subject = SubjectOfFile(l.file);
      if (std::find(it->subjects.begin(), it->subjects.end(), subject) == it->subjects.end()) it->subjects.push_back(subject);
      it->seconds += l.clip.clip.sample_rate > 0 ? l.clip.clip.frame_count / l.clip.clip.sample_rate : 0.0;
    }
    if (candidates.empty())
      throw Error("no usable clips among the inputs (none has Euler joint channels; quaternion rigs such as glTF and FBX train "
                  "through --training-skeleton, an Euler skeleton they are retargeted onto)");
    reference = std::max_element(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
                  return a.subjects.size() != b.subjects.size() ? a.subjects.size() < b.subjects.size() : a.seconds < b.seconds;
                })->layout;
  }
  if (!out.reference)
    for (const Loaded& l : loaded)
      if (l.layout && l.layout->SameLayout(*reference)) {
        out.reference = l.clip.clip.skeleton;
        break;
      }
  for (Loaded& l : loaded) {
    if (l.layout && l.layout->SameLayout(*reference)) {
      out.files.push_back(l.file);
      out.measured_joints.emplace_back();
      out.subject_of_clip.push_back(SubjectOfFile(l.file));
      out.clips.push_back(std::move(l.clip));
      continue;
    }
    const std::string why = l.layout ? "pose layout differs (" + std::to_string(l.layout->size()) + " DOFs, first joint '" +
                                           (l.layout->size() ? l.layout->dofs()[0].joint : std::string("-")) + "')"
                                     : std::string("no Euler joint channels");
    if (other == OtherLayouts::kSkip || !out.reference) {
      out.skipped.push_back(l.file + ": " + why);
      continue;
    }
    try {
      const RetargetMap map = FindRetargetMap(*l.clip.clip.skeleton, *out.reference);
      ImportedClip on_reference = l.clip;
      on_reference.clip = RetargetClip(l.clip.clip, out.reference, map);
      out.files.push_back(l.file);
      out.measured_joints.push_back(MeasuredJoints(map, *out.reference));
      out.subject_of_clip.push_back(SubjectOfFile(l.file));
      out.clips.push_back(std::move(on_reference));
      ++out.retargeted;
    } catch (const Error& e) {
      out.skipped.push_back(l.file + ": " + why + ", and it does not retarget: " + e.what());
    }
  }
  if (out.clips.empty()) throw Error("no usable clips among the inputs");
  return out;
}

std::vector<const Clip*> ClipPointers(const std::vector<ImportedClip>& clips, const std::vector<int>& which) {
  std::vector<const Clip*> out;
  for (const int i : which) out.push_back(&clips[static_cast<std::size_t>(i)].clip);
  return out;
}

TrainingClips SelectClips(const PoseInputs& inputs, const std::vector<int>& which) {
  TrainingClips out;
  for (const int i : which) {
    const std::size_t k = static_cast<std::size_t>(i);
    out.clips.push_back(&inputs.clips[k].clip);
    out.measured_joints.push_back(inputs.measured_joints[k]);
    out.subject_of_clip.push_back(inputs.subject_of_clip[k]);
  }
  return out;
}

void AddMirrorImages(TrainingClips& clips) {
  const std::size_t n = clips.clips.size();
  for (std::size_t i = 0; i < n; ++i) {
    try {
      const SkeletonMirror mirror = FindSkeletonMirror(*clips.clips[i]->skeleton);
      clips.owned.push_back(MirrorClip(*clips.clips[i], mirror));
      std::vector<bool> measured;
      if (!clips.measured_joints[i].empty()) {
        measured.resize(clips.measured_joints[i].size());
        for (std::size_t j = 0; j < measured.size(); ++j) measured[j] = clips.measured_joints[i][static_cast<std::size_t>(mirror.partner[j])];
      }
      clips.clips.push_back(&clips.owned.back());
      clips.measured_joints.push_back(std::move(measured));
      clips.subject_of_clip.push_back(clips.subject_of_clip[i]);
    } catch (const Error& e) {
      std::fprintf(stderr, "warning: clip %zu not mirrored: %s\n", i, e.what());
    }
  }
}

std::vector<ImportedClip> ImportRetargetSources(const std::vector<std::string>& files, const ImportOptions& options) {
  std::vector<ImportedClip> out;
  for (const std::string& file : files) out.push_back(ImportClip(file, options));
  return out;
}

void AddRetargetedClips(const std::vector<ImportedClip>& sources, const std::shared_ptr<const Skeleton>& target, TrainingClips& clips) {
  for (const ImportedClip& source : sources) {
    try {
      const RetargetMap map = FindRetargetMap(*source.clip.skeleton, *target);
      clips.owned.push_back(RetargetClip(source.clip, target, map));
      clips.measured_joints.push_back(MeasuredJoints(map, *target));
    } catch (const Error& e) {
      throw Error(source.source.path + ": " + e.what());
    }
    clips.clips.push_back(&clips.owned.back());
    clips.subject_of_clip.push_back(SubjectOfFile(source.source.path));
  }
}

PoseSet TrainingPoses(const TrainingClips& clips, const PoseSetOptions& options, int cap_per_subject) {
  const PoseSet all = ExtractPoses(clips.clips, clips.measured_joints, options);
  if (cap_per_subject <= 0) return all;
  std::vector<std::string> names;
  std::vector<int> group;
  for (const std::string& s : clips.subject_of_clip) {
    const auto it = std::find(names.begin(), names.end(), s);
    group.push_back(static_cast<int>(it - names.begin()));
    if (it == names.end()) names.push_back(s);
  }
  return CapPosesPerGroup(all, group, cap_per_subject);
}

}  // namespace wavanim::cli
