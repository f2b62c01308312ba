// libFuzzer: any bytes given to the BVH reader either load or throw ImportError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "wavanim/bake/error.h"
#include "wavanim/bake/import/bvh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const wavanim::ImportedClip clip = wavanim::ImportBvh(text, "fuzz.bvh");
    if (!clip.clip.Validate().empty()) __builtin_trap();  // a loaded clip is always valid
  } catch (const wavanim::ImportError&) {
  }
  return 0;
}
