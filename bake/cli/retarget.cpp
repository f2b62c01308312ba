#include <cstdio>

#include "arguments.h"
#include "commands.h"
#include "pose_inputs.h"
#include "wavanim/bake/export/export.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/bake/retarget.h"

namespace wavanim::cli {

int Retarget(const std::vector<std::string>& argv) {
  std::set<std::string> valued = kImportOptionNames;
  valued.insert({"output", "onto", "reference-frame", "map"});
  const Arguments args(argv, valued, {"quiet"});
  if (args.help()) {
    std::printf("usage: wavanim retarget IN --onto SKELETON -o OUT [--map T=S[,T=S...]] [--reference-frame N] [--quiet]\n"
                "                        [import options]\n\n"
                "Plays the clip IN on the skeleton of SKELETON (any clip file, or an .asf) and writes it to OUT\n"
                "(.bvh, .glb, .gltf; written to a temporary file and renamed). Joints pair by humanoid role (CMU ASF,\n"
                "Motionbuilder, Daz/Poser and Mixamo names) or equal names; each copies its partner's change of\n"
                "model-space rotation since the reference pose, after turning its rest bone onto the source's; the\n"
                "root moves by the source's, scaled by the two hip heights (docs/retarget.md).\n"
                "--map T=S,...: target joint T follows source joint S (T= : follows nothing), over the automatic pairing;\n"
                "hips, thighs and upper arms so paired need no known names.\n"
                "--reference-frame N|rest: IN's frame whose pose matches SKELETON's rest pose (default: IN's rest pose\n"
                "when it stands upright, else the frame of IN that stands most nearly so; rest: the rest pose always).\n"
                "Prints which joint follows which to stderr unless --quiet.\n\n%s",
                kImportOptionsHelp);
    return 0;
  }
  if (args.positional().size() != 1) throw UsageError("expected exactly one input file");
  const auto output = args.value("output"), onto = args.value("onto");
  if (!output) throw UsageError("missing -o OUT");
  if (!onto) throw UsageError("missing --onto SKELETON");
  RetargetOptions options;
  if (args.value("reference-frame") == "rest")
    options.reference_frame = RetargetOptions::kRestPose;
  else if (args.value("reference-frame"))
    options.reference_frame = static_cast<int>(args.number("reference-frame", 0));
  if (options.reference_frame < RetargetOptions::kRestPose) throw UsageError("--reference-frame: expected a frame number or 'rest'");
  const ImportOptions import_options = ImportOptionsFrom(args);
  const ImportedClip source = ImportClip(args.positional()[0], import_options);
  ImportedClip target = ImportClip(*onto, import_options);
  std::vector<std::pair<std::string, std::string>> pairs;
  if (const auto map_arg = args.value("map"))
    for (const std::string& pair : SplitList(*map_arg)) {
      const std::size_t eq = pair.find('=');
      if (eq == std::string::npos || eq == 0) throw UsageError("--map: expected TARGET=SOURCE, got '" + pair + "'");
      pairs.emplace_back(pair.substr(0, eq), pair.substr(eq + 1));
    }
  const RetargetMap map = FindRetargetMap(*source.clip.skeleton, *target.clip.skeleton, pairs);
  if (!args.flag("quiet")) {
    const Skeleton& t = *target.clip.skeleton;
    std::fprintf(stderr, "%d of %d joints of %s (names read as %s) follow %s (%s):\n", map.mapped, t.joint_count(), onto->c_str(),
                 map.target_convention.c_str(), args.positional()[0].c_str(), map.source_convention.c_str());
    for (int j = 0; j < t.joint_count(); ++j)
      std::fprintf(stderr, "  %-20s <- %s\n", t.joints[j].name.c_str(),
                   map.source_of[j] >= 0 ? source.clip.skeleton->joints[map.source_of[j]].name.c_str() : "(rest)");
  }
  // The automatic choice made once here, so that it can be said and need not be made again by the retarget.
  if (options.reference_frame == RetargetOptions::kAutomatic) {
    const int frame = ChooseReferenceFrame(source.clip);
    options.reference_frame = frame >= 0 ? frame : RetargetOptions::kRestPose;
    if (frame >= 0 && !args.flag("quiet"))
      std::fprintf(stderr, "reference pose: frame %d (the rest pose of %s does not stand upright)\n", frame, args.positional()[0].c_str());
  }
  target.clip = RetargetClip(source.clip, target.clip.skeleton, map, options);
  target.source.animation_name = source.source.animation_name;
  for (const std::string& w : ExportClip(target, *output)) std::fprintf(stderr, "warning: %s\n", w.c_str());
  return 0;
}

}  // namespace wavanim::cli
