// libFuzzer: glTF, as GLB when the input starts with the GLB magic, else JSON.
// External buffers resolve in an empty folder (none can be read).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_invariants.h"
#include "wavanim/bake/import/gltf.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  const bool binary = bytes.compare(0, 4, "glTF") == 0;
  const wavanim::ImportOptions options = wavanim::fuzz::FuzzOptions();
  try {
    wavanim::fuzz::CheckClip(wavanim::ImportGltf(bytes, "fuzz.gltf", binary, options, "/nonexistent"), options);
  } catch (const wavanim::ImportError& e) {
    wavanim::fuzz::CheckError(e, "fuzz.gltf");
  }
  return 0;
}
