// What an importer returns: the clip (metres, radians) plus what is known of
// its source, which the exporters use to write the same layout and unit back.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wavanim/bake/annotated_event.h"
#include "wavanim/base/input_limits.h"
#include "wavanim/runtime/clip.h"

namespace wavanim {

enum class SourceFormat { kBvh, kAsfAmc, kGltf, kAclSjson, kSynthetic, kWaveletClip, kFbx, kCollada };
const char* SourceFormatName(SourceFormat format);  // "bvh", "asf/amc", "gltf", "acl-sjson", "synthetic", "wclip", "fbx", "collada"

struct GltfDocument;  // the parsed source glTF (bake/src/import/gltf_document.h)

struct SourceInfo {
  SourceFormat format = SourceFormat::kSynthetic;
  std::string path;
  // Length unit of the source: metres per source unit, its name ("cm",
  // "asf-unit", "m", ...) and how it was chosen ("stated in the file",
  // "--unit", "guessed from the rest-pose height 1.71 m", ...).
  double unit_in_metres = 1.0;
  std::string unit_name = "m";
  std::string unit_reason = "metres by definition";
  // glTF: the source document and, per joint, the node it came from, so the
  // exporter can write the animation back onto the original skin and mesh.
  std::shared_ptr<const GltfDocument> gltf;
  std::vector<int> gltf_nodes;
  std::string animation_name;
  // glTF, FBX, Collada: every animation (take) the file holds, in file order.
  std::vector<std::string> animation_names;
  // ACL clips: their error threshold (cm) and per-bone shell distances (cm).
  std::optional<double> acl_error_threshold_cm;
  std::vector<double> acl_vertex_distance_cm;
  // .wclip: how it is stored and what the runtime holds once it is loaded.
  struct WclipAsset {
    std::string file_coding;  // "resident", "packed" or "range"
    std::string loaded_form;  // "resident" or "packed"
    std::size_t file_bytes = 0, loaded_bytes = 0;
    int levels = 0, levels_of_detail = 0, streaming_parts = 0;
  };
  std::optional<WclipAsset> wclip;
};

struct ImportedClip {
  Clip clip;
  SourceInfo source;
  // Events and sync markers the source holds (glTF: the animation's extras,
  // docs/formats.md#gltf-events), in file order.
  std::vector<AnnotatedEvent> events;
};

struct ImportOptions {
  // BVH: metres per file unit, overriding the guess (--unit).
  std::optional<double> unit_in_metres;
  std::string unit_name;
  // AMC: the skeleton file (--asf); empty = find it by CMU naming.
  std::string asf_path;
  // AMC: sample rate, not stored in the file (--fps); CMU captures at 120 Hz.
  double amc_sample_rate = 120.0;
  // glTF: which animation (name or index; empty = the first) and the resampling
  // rate (0 = the densest key rate of that animation).
  std::string gltf_animation;
  double gltf_sample_rate = 0.0;
  // .wclip baked without its skeleton: a clip file with the same skeleton (--skeleton).
  std::string wclip_skeleton_path;
  // glTF: external buffers may be read from this folder and below (--allow-files-under);
  // empty = only the glTF's own folder and below.
  std::string gltf_file_root;
  // Caps on untrusted input (docs/security.md).
  InputLimits limits;
};

// Parses "m", "cm", "mm", "in", "inch", "ft", "asf" (1/0.45 inch) or a number of metres.
std::optional<std::pair<double, std::string>> ParseLengthUnit(const std::string& text);

}  // namespace wavanim
