#include "lzf_decompress.h"

namespace wavanim::capture {

std::string LzfDecompress(std::string_view in, std::size_t out_size, std::string* out) {
  out->assign(out_size, '\0');
  std::size_t ip = 0, op = 0;
  while (ip < in.size()) {
    const unsigned ctrl = static_cast<unsigned char>(in[ip++]);
    if (ctrl < 32) {  // literal run of ctrl + 1 bytes
      const std::size_t n = ctrl + 1;
      if (in.size() - ip < n) return "LZF literal run past the end of the compressed data";
      if (out_size - op < n) return "LZF data decompresses to more than the declared size";
      for (std::size_t i = 0; i < n; ++i) (*out)[op++] = in[ip++];
      continue;
    }
    std::size_t length = ctrl >> 5;
    if (length == 7) {
      if (ip >= in.size()) return "LZF length byte past the end of the compressed data";
      length += static_cast<unsigned char>(in[ip++]);
    }
    if (ip >= in.size()) return "LZF offset byte past the end of the compressed data";
    const std::size_t back = ((ctrl & 0x1fu) << 8) + static_cast<unsigned char>(in[ip++]) + 1;
    length += 2;
    if (back > op) return "LZF back-reference before the start of the output";
    if (out_size - op < length) return "LZF data decompresses to more than the declared size";
    for (std::size_t i = 0; i < length; ++i, ++op) (*out)[op] = (*out)[op - back];  // may overlap: byte by byte
  }
  if (op != out_size) return "LZF data decompresses to " + std::to_string(op) + " bytes, not the declared " + std::to_string(out_size);
  return {};
}

}  // namespace wavanim::capture
