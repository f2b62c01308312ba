// libFuzzer: ASF + AMC. The input is split at the first "\n%\n" into the ASF
// and the AMC text (no separator: the ASF alone).
#include <cstddef>
#include <cstdint>
#include <string>

#include "wavanim/bake/error.h"
#include "wavanim/bake/import/asf_amc.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::size_t split = text.find("\n%\n");
  try {
    const wavanim::ImportedClip clip =
        split == std::string::npos
            ? wavanim::ImportAsf(text, "fuzz.asf")
            : wavanim::ImportAsfAmc(text.substr(0, split), "fuzz.asf", text.substr(split + 3), "fuzz.amc");
    if (!clip.clip.Validate().empty()) __builtin_trap();
  } catch (const wavanim::ImportError&) {
  }
  return 0;
}
