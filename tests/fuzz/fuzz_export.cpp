// libFuzzer: an importer followed by an exporter, and the exported bytes read
// back. Byte 0 picks the input format (BVH, ASF[+AMC], glTF, ACL sjson), the
// rest is the file. Built twice: fuzz_export_bvh (WAVANIM_FUZZ_EXPORT_GLTF=0)
// and fuzz_export_gltf (=1). What the exporter writes must read back with the
// same joints and frames; a refusal must be a one-line Error.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_invariants.h"
#include "wavanim/bake/export/bvh.h"
#include "wavanim/bake/export/gltf.h"
#include "wavanim/bake/import/acl_sjson.h"
#include "wavanim/bake/import/asf_amc.h"
#include "wavanim/bake/import/bvh.h"
#include "wavanim/bake/import/gltf.h"

namespace {

wavanim::ImportedClip Import(int format, const std::string& text, const wavanim::ImportOptions& options) {
  switch (format) {
    case 0: return wavanim::ImportBvh(text, "fuzz.bvh", options);
    case 1: {
      const std::size_t split = text.find("\n%\n");
      return split == std::string::npos
                 ? wavanim::ImportAsf(text, "fuzz.asf", options)
                 : wavanim::ImportAsfAmc(text.substr(0, split), "fuzz.asf", text.substr(split + 3), "fuzz.amc", options);
    }
    case 2: return wavanim::ImportGltf(text, "fuzz.gltf", text.compare(0, 4, "glTF") == 0, options, "/nonexistent");
    default: return wavanim::ImportAclSjson(text, "fuzz.acl.sjson", options);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const int format = data[0] % 4;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  const wavanim::ImportOptions options = wavanim::fuzz::FuzzOptions();
  wavanim::ImportedClip clip;
  try {
    clip = Import(format, text, options);
  } catch (const wavanim::ImportError&) {
    return 0;  // the importer targets check these messages
  }
  wavanim::fuzz::CheckClip(clip, options);
  std::string exported;
  try {
#if WAVANIM_FUZZ_EXPORT_GLTF
    exported = wavanim::ExportGltf(clip, /*binary=*/true);
#else
    exported = wavanim::ExportBvh(clip);
#endif
  } catch (const wavanim::Error& e) {
    wavanim::fuzz::CheckError(e, "");
    return 0;
  }
  try {
#if WAVANIM_FUZZ_EXPORT_GLTF
    const wavanim::ImportedClip back = wavanim::ImportGltf(exported, "back.glb", true, options, "/nonexistent");
#else
    const wavanim::ImportedClip back = wavanim::ImportBvh(exported, "back.bvh", options);
#endif
    wavanim::fuzz::CheckClip(back, options);
#if WAVANIM_FUZZ_EXPORT_GLTF
    // glTF stores key times, not a rate: the reader resamples at the densest
    // key rate up to 480 Hz (docs/formats.md), so faster clips come back slower.
    const bool same_rate = clip.clip.sample_rate <= 480.0;
#else
    const bool same_rate = true;
#endif
    if (same_rate && back.clip.frame_count != clip.clip.frame_count) __builtin_trap();
    if (back.clip.skeleton->joint_count() != clip.clip.skeleton->joint_count()) __builtin_trap();
  } catch (const wavanim::ImportError&) {
    __builtin_trap();  // the exporter wrote what its own reader refuses
  }
  return 0;
}
