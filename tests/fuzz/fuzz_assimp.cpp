// libFuzzer: the Assimp path (docs/formats.md#fbx), as Collada when the input
// starts with '<', else as FBX (binary or ASCII).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_invariants.h"
#include "wavanim/bake/import/assimp_scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  const bool collada = !bytes.empty() && bytes[0] == '<';
  const std::string file = collada ? "fuzz.dae" : "fuzz.fbx";
  const wavanim::ImportOptions options = wavanim::fuzz::FuzzOptions();
  try {
    wavanim::fuzz::CheckClip(wavanim::ImportAssimpScene(bytes, file, collada ? "dae" : "fbx", options), options);
  } catch (const wavanim::ImportError& e) {
    wavanim::fuzz::CheckError(e, file);
  }
  return 0;
}
