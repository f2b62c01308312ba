// libFuzzer: ACL's .acl.sjson clips through the SJSON parser.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_invariants.h"
#include "wavanim/bake/import/acl_sjson.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const wavanim::ImportOptions options = wavanim::fuzz::FuzzOptions();
  try {
    wavanim::fuzz::CheckClip(wavanim::ImportAclSjson(text, "fuzz.acl.sjson", options), options);
  } catch (const wavanim::ImportError& e) {
    wavanim::fuzz::CheckError(e, "fuzz.acl.sjson");
  }
  return 0;
}
