// libFuzzer: ASF + AMC. The input is split at the first "\n%\n" into the ASF
// and the AMC text (no separator: the ASF alone).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_invariants.h"
#include "wavanim/bake/import/asf_amc.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::size_t split = text.find("\n%\n");
  const wavanim::ImportOptions options = wavanim::fuzz::FuzzOptions();
  try {
    wavanim::fuzz::CheckClip(split == std::string::npos
                                 ? wavanim::ImportAsf(text, "fuzz.asf", options)
                                 : wavanim::ImportAsfAmc(text.substr(0, split), "fuzz.asf", text.substr(split + 3), "fuzz.amc", options),
                             options);
  } catch (const wavanim::ImportError& e) {
    wavanim::fuzz::CheckError(e, "fuzz.a");
  }
  return 0;
}
