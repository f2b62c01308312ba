// Whitespace-separated token reader with line numbers, shared by the BVH,
// ASF and AMC readers. Tokens never contain spaces, tabs, CR or LF; "\r\n"
// and "\n" both end a line. All number parsing is strict: the whole token
// must be a finite number. A leading UTF-8 byte-order mark is skipped.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "wavanim/base/input_limits.h"

namespace wavanim {

// Parses a whole token as a finite double ("1", "-.5", "+2e-3"); nullopt otherwise.
std::optional<double> ParseFiniteDouble(std::string_view token);
// Parses a whole token as a base-10 integer; nullopt otherwise.
std::optional<long long> ParseInteger(std::string_view token);

// Reads a whole regular file into memory; throws ImportError if it cannot be
// read, is a directory or device, or is larger than `max_bytes`.
std::string ReadFileBytes(const std::string& path, std::uint64_t max_bytes = InputLimits{}.max_file_bytes);

// `text` without a leading UTF-8 byte-order mark (which editors on Windows write).
std::string_view WithoutByteOrderMark(std::string_view text);

class TextScanner {
 public:
  TextScanner(std::string_view text, std::string file_name);

  struct Token {
    std::string_view text;  // empty at end of input
    int line = 0;
  };

  // Next token, skipping whitespace and line breaks; empty text at the end.
  Token Next();
  Token Peek();
  bool AtEnd();
  // The rest of the current line (trimmed), consuming it and its line break.
  Token RestOfLine();
  // True if the next token is on the current line (no line break before it).
  bool MoreOnLine();
  int line() const { return line_; }

  // Helpers that throw ImportError naming file and line.
  Token Expect(std::string_view keyword);
  double ExpectNumber(std::string_view what);
  long long ExpectInteger(std::string_view what);
  [[noreturn]] void Fail(int line, const std::string& what) const;
  const std::string& file_name() const { return file_; }

 private:
  void SkipSpaces();  // spaces and tabs and CR, not LF

  std::string_view text_;
  std::string file_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

}  // namespace wavanim
