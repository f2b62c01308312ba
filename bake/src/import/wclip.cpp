#include "wavanim/bake/import/wclip.h"

#include <memory>

#include "wavanim/bake/codec/foot_correction.h"
#include "wavanim/bake/codec/reference_decoder.h"
#include "wavanim/base/error.h"
#include "wavanim/base/input_limits.h"
#include "wavanim/base/text_scanner.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/runtime/compact_clip.h"
#include "wavanim/runtime/wavelet_clip.h"

namespace wavanim {

ImportedClip ImportWclipFile(const std::string& path, const ImportOptions& options) {
  WaveletClipFile file;
  const std::string bytes = ReadFileBytes(path, options.limits.max_file_bytes);
  if (std::string e = file.Assign({reinterpret_cast<const std::byte*>(bytes.data()), bytes.size()}, path); !e.empty())
    throw ImportError(path, "", e.substr(e.find(": ") == std::string::npos ? 0 : e.find(": ") + 2));
  // Decoding makes frames x channels floats: the caps of any other clip apply.
  CheckFrameCount(file.clip().frame_count(), static_cast<long long>(file.clip().signals().size()),
                  options.limits, path, "header");
  ImportedClip out;
  out.source.format = SourceFormat::kWaveletClip;
  out.source.path = path;
  SourceInfo::WclipAsset asset;
  const WaveletClip& loaded = file.clip();
  asset.file_coding = IsCompactClip({reinterpret_cast<const std::byte*>(bytes.data()), bytes.size()}) ? "range" : loaded.resident() ? "resident" : "packed";
  asset.loaded_form = loaded.resident() ? "resident" : "packed";
  asset.file_bytes = bytes.size();
  asset.loaded_bytes = loaded.size_bytes();
  asset.levels = loaded.levels();
  asset.levels_of_detail = loaded.detail_levels() + 1;
  asset.streaming_parts = loaded.streaming_part_count();
  out.source.wclip = asset;
  std::shared_ptr<Skeleton> skeleton = std::make_shared<Skeleton>();
  if (!options.wclip_skeleton_path.empty()) {
    ImportOptions inner = options;
    inner.wclip_skeleton_path.clear();
    const ImportedClip other = ImportClip(options.wclip_skeleton_path, inner);
    *skeleton = *other.clip.skeleton;
    out.source.unit_in_metres = other.source.unit_in_metres;
    out.source.unit_name = other.source.unit_name;
    out.source.unit_reason = "the unit of " + options.wclip_skeleton_path;
  } else {
    double unit = 1.0;
    if (std::string e = ReadEmbeddedSkeleton(file.clip(), skeleton.get(), &unit); !e.empty())
      throw ImportError(path, "skeleton section", e + " (for a clip baked with --strip-skeleton, give --skeleton FILE)");
    out.source.unit_in_metres = unit;
    out.source.unit_name = unit == 0.01 ? "cm" : unit == 1.0 ? "m" : std::to_string(unit) + " m";
    out.source.unit_reason = "recorded in the asset";
  }
  if (std::string e = file.clip().CheckSkeleton(*skeleton); !e.empty()) throw ImportError(path, "", e);
  out.clip = DecodeWaveletClip(file.clip(), skeleton);
  ApplyFootCorrection(file.clip(), &out.clip);
  // Its events and sync markers, so that converting or re-baking keeps them
  // (a root-motion track is not applied back: the decoded clip is in place).
  const ClipAnnotations& annotations = file.clip().annotations();
  for (int i = 0; i < annotations.event_count(); ++i) {
    const ClipEvent e = annotations.event(i);
    out.events.push_back({e.time, std::string(e.name), e.kind});
  }
  return out;
}

}  // namespace wavanim
