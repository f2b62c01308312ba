// The text of the tool's JSON reports: indented two spaces; a string that is
// not UTF-8 gets U+FFFD for its bad bytes instead of an exception (names are
// made valid where they are put in, utf8.h; this is the backstop).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace wavanim::cli {

template <typename Json>
std::string JsonText(const Json& j) {
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace wavanim::cli
