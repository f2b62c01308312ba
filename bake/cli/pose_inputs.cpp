#include "pose_inputs.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>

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
    std::vector<std::string> found;
    for (const fs::path& p : FilesUnder(input, [](const fs::path& f) {
           std::string ext = f.extension().string();
           std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
           return ext == ".amc" || ext == ".bvh";
         }))
      found.push_back(p.string());
    if (found.empty()) throw Error(input + ": no .amc or .bvh files in this folder");
    files.insert(files.end(), found.begin(), found.end());
  }
  return files;
}

PoseInputs LoadPoseInputs(const std::vector<std::string>& files, const ImportOptions& options, const PoseLayout* layout) {
  PoseInputs out;
  std::optional<PoseLayout> reference;
  if (layout) reference = *layout;
  for (const std::string& file : files) {
    ImportedClip clip = ImportClip(file, options);
    PoseLayout clip_layout;
    try {
      clip_layout = PoseLayout::FromSkeleton(*clip.clip.skeleton);
    } catch (const Error& e) {
      out.skipped.push_back(file + ": " + e.what());
      continue;
    }
    if (!reference) reference = clip_layout;
    if (!clip_layout.SameLayout(*reference)) {
      out.skipped.push_back(file + ": pose layout differs (" + std::to_string(clip_layout.size()) + " DOFs, first joint '" +
                            (clip_layout.size() ? clip_layout.dofs()[0].joint : std::string("-")) + "')");
      continue;
    }
    out.files.push_back(file);
    out.clips.push_back(std::move(clip));
  }
  if (out.clips.empty()) throw Error("no usable clips among the inputs");
  return out;
}

std::vector<const Clip*> ClipPointers(const std::vector<ImportedClip>& clips, const std::vector<int>& which) {
  std::vector<const Clip*> out;
  for (const int i : which) out.push_back(&clips[static_cast<std::size_t>(i)].clip);
  return out;
}

void AddMirrorImages(std::vector<const Clip*>& clips, std::deque<Clip>& mirrored) {
  const std::size_t n = clips.size();
  for (std::size_t i = 0; i < n; ++i) {
    try {
      mirrored.push_back(MirrorClip(*clips[i], FindSkeletonMirror(*clips[i]->skeleton)));
      clips.push_back(&mirrored.back());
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

void AddRetargetedClips(const std::vector<ImportedClip>& sources, const std::shared_ptr<const Skeleton>& target, std::vector<const Clip*>& clips,
                        std::deque<Clip>& retargeted) {
  for (const ImportedClip& source : sources) {
    try {
      retargeted.push_back(RetargetClip(source.clip, target, FindRetargetMap(*source.clip.skeleton, *target)));
    } catch (const Error& e) {
      throw Error(source.source.path + ": " + e.what());
    }
    clips.push_back(&retargeted.back());
  }
}

}  // namespace wavanim::cli
