#include "wavanim/bake/imported_clip.h"

#include "wavanim/base/text_scanner.h"

namespace wavanim {

const char* SourceFormatName(SourceFormat format) {
  switch (format) {
    case SourceFormat::kBvh: return "bvh";
    case SourceFormat::kAsfAmc: return "asf/amc";
    case SourceFormat::kGltf: return "gltf";
    case SourceFormat::kAclSjson: return "acl-sjson";
    case SourceFormat::kSynthetic: return "synthetic";
    case SourceFormat::kWaveletClip: return "wclip";
    case SourceFormat::kFbx: return "fbx";
    case SourceFormat::kCollada: return "collada";
  }
  return "unknown";
}

std::optional<std::pair<double, std::string>> ParseLengthUnit(const std::string& text) {
  static const std::pair<const char*, double> kUnits[] = {
      {"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}, {"in", 0.0254}, {"inch", 0.0254}, {"ft", 0.3048}, {"asf", 0.0254 / 0.45}};
  for (const auto& [name, metres] : kUnits)
    if (text == name) return std::make_pair(metres, std::string(name));
  if (const auto v = ParseFiniteDouble(text); v && *v > 0) return std::make_pair(*v, text + " m");
  return std::nullopt;
}

}  // namespace wavanim
