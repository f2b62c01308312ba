#include "wavanim/base/error.h"

namespace wavanim {

std::string ElideForMessage(std::string_view text, std::size_t max_chars) {
  std::string out;
  if (text.size() <= max_chars) {
    out.assign(text);
  } else {
    const std::size_t tail = max_chars / 4, head = max_chars - tail;
    out.assign(text.substr(0, head));
    out += " ... ";
    out += text.substr(text.size() - tail);
  }
  for (char& c : out)
    if (c == '\n' || c == '\r') c = ' ';
  return out;
}

ImportError::ImportError(const std::string& file, const std::string& where, const std::string& what)
    : Error(ElideForMessage(file, 200) + (where.empty() ? "" : ":" + ElideForMessage(where, 80)) + ": " + ElideForMessage(what)) {}

}  // namespace wavanim
