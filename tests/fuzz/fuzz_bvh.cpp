// libFuzzer: any bytes given to the BVH reader either load a clip that keeps
// the invariants (fuzz_invariants.h) or throw a one-line ImportError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_invariants.h"
#include "wavanim/bake/import/bvh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const wavanim::ImportOptions options = wavanim::fuzz::FuzzOptions();
  try {
    wavanim::fuzz::CheckClip(wavanim::ImportBvh(text, "fuzz.bvh", options), options);
  } catch (const wavanim::ImportError& e) {
    wavanim::fuzz::CheckError(e, "fuzz.bvh");
  }
  return 0;
}
