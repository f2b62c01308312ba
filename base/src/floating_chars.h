// Locale-free double <-> text for the standard libraries that lack the
// floating-point std::to_chars / std::from_chars (emscripten's libc++ 14, the
// WebAssembly build of web/): there, snprintf("%.*g") and strtod, which in
// that C library always use the "C" locale. Elsewhere the standard calls.
#pragma once

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <system_error>

namespace wavanim::detail {

// Writes `value` with `digits` significant digits (%g style) into
// [first, last); returns the end of the text.
inline char* ToCharsGeneral(char* first, char* last, double value, int digits) {
#if defined(__cpp_lib_to_chars)
  return std::to_chars(first, last, value, std::chars_format::general, digits).ptr;
#else
  const int n = std::snprintf(first, static_cast<std::size_t>(last - first), "%.*g", digits, value);
  return n < 0 ? first : first + std::min<std::ptrdiff_t>(n, last - first - 1);
#endif
}

// Parses a decimal number (as std::from_chars, general format) from
// [first, last); returns the end of what was read and an error code.
inline std::from_chars_result FromCharsDouble(const char* first, const char* last, double& value) {
#if defined(__cpp_lib_to_chars)
  return std::from_chars(first, last, value);
#else
  // from_chars reads no leading space, sign '+' or hexadecimal; strtod would.
  if (first == last || *first == ' ' || *first == '\t' || *first == '\n' || *first == '+') return {first, std::errc::invalid_argument};
  for (const char* p = first; p != last; ++p)
    if (*p == 'x' || *p == 'X') return {first, std::errc::invalid_argument};
  const std::string text(first, last);
  char* end = nullptr;
  const double parsed = std::strtod(text.c_str(), &end);
  if (end == text.c_str()) return {first, std::errc::invalid_argument};
  value = parsed;
  return {first + (end - text.c_str()), std::errc()};
#endif
}

}  // namespace wavanim::detail
