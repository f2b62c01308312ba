// libFuzzer: ACL .acl.sjson clips (and the SJSON parser under them).
#include <cstddef>
#include <cstdint>
#include <string>

#include "wavanim/bake/error.h"
#include "wavanim/bake/import/acl_sjson.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const wavanim::ImportedClip clip = wavanim::ImportAclSjson(text, "fuzz.acl.sjson");
    if (!clip.clip.Validate().empty()) __builtin_trap();
  } catch (const wavanim::ImportError&) {
  }
  return 0;
}
