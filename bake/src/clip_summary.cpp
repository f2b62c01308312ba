#include "wavanim/bake/clip_summary.h"

#include <nlohmann/json.hpp>

#include "wavanim/bake/utf8.h"

namespace wavanim {

int CountAnimatedChannels(const Clip& clip) {
  int animated = 0;
  for (int c = 0; c < clip.channel_count(); ++c) {
    const auto s = clip.channel(c);
    for (const float v : s) {
      if (v != s[0]) {
        ++animated;
        break;
      }
    }
  }
  return animated;
}

std::string ClipSummaryJson(const ImportedClip& imported) {
  const Clip& clip = imported.clip;
  const Skeleton& skeleton = *clip.skeleton;
  nlohmann::ordered_json j;
  j["format"] = SourceFormatName(imported.source.format);
  j["path"] = ValidUtf8(imported.source.path);
  if (!imported.source.animation_name.empty()) j["animation"] = ValidUtf8(imported.source.animation_name);
  if (imported.source.animation_names.size() > 1) {  // the others a --take / --animation can choose
    nlohmann::ordered_json names = nlohmann::ordered_json::array();
    for (const std::string& n : imported.source.animation_names) names.push_back(ValidUtf8(n));
    j["animations"] = names;
  }
  if (const auto& a = imported.source.wclip) {
    j["asset"] = {{"file_coding", a->file_coding}, {"file_bytes", a->file_bytes}, {"loaded_form", a->loaded_form},
                  {"bytes_in_memory", a->loaded_bytes}, {"wavelet_levels", a->levels}, {"levels_of_detail", a->levels_of_detail},
                  {"streaming_parts", a->streaming_parts}};
  }
  j["joints"] = skeleton.joint_count();
  j["end_sites"] = skeleton.end_sites.size();
  j["frames"] = clip.frame_count;
  j["sample_rate"] = clip.sample_rate;
  j["duration_s"] = clip.duration();
  j["channels"] = clip.channel_count();
  j["animated_channels"] = CountAnimatedChannels(clip);
  int euler = 0, quaternion = 0, translation = 0, scale = 0;
  for (const Channel& ch : skeleton.channels) {
    euler += IsEuler(ch.type);
    quaternion += IsQuaternion(ch.type);
    translation += IsTranslation(ch.type);
    scale += IsScale(ch.type);
  }
  j["channel_types"] = {{"translation", translation}, {"euler", euler}, {"quaternion", quaternion}, {"scale", scale}};
  j["unit"] = {{"name", imported.source.unit_name},
               {"metres", imported.source.unit_in_metres},
               {"reason", imported.source.unit_reason}};
  nlohmann::ordered_json names = nlohmann::ordered_json::array();
  for (const Joint& joint : skeleton.joints) names.push_back(ValidUtf8(joint.name));
  j["joint_names"] = names;
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(skeleton.LayoutHash()));
  j["layout_hash"] = hash;
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace wavanim
