// libFuzzer: glTF, as GLB when the input starts with the GLB magic, else JSON.
#include <cstddef>
#include <cstdint>
#include <string>

#include "wavanim/bake/error.h"
#include "wavanim/bake/import/gltf.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  const bool binary = bytes.compare(0, 4, "glTF") == 0;
  try {
    wavanim::ImportOptions options;
    const wavanim::ImportedClip clip = wavanim::ImportGltf(bytes, "fuzz.gltf", binary, options, "/nonexistent");
    if (!clip.clip.Validate().empty()) __builtin_trap();
  } catch (const wavanim::ImportError&) {
  }
  return 0;
}
