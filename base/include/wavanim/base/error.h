// Errors of the libraries above the runtime (bake, priors, poser, tools).
// Every message names the file, the place in it
// (line, byte offset or JSON path) and what is wrong, e.g.
//   "walk.bvh:212: expected 96 values in frame 17, found 95"
// The command-line tool prints what() on one line and exits with 1. Parts that
// come from the input (a token, a name, a path) are elided to a few hundred
// characters, so that a hostile file cannot make a message of megabytes.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace wavanim {

// `text` if at most `max_chars` long, else its start and end around " ... ";
// line breaks become spaces, so a message stays one line.
std::string ElideForMessage(std::string_view text, std::size_t max_chars = 300);

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A problem with an input file. `where` is e.g. "12" (a line), "byte 40",
// "nodes[3].children[1]", or empty when the problem is the whole file.
class ImportError : public Error {
 public:
  // Out of line: the message is built in one place (inlined into every
  // reader, GCC 12 at -O3 also reports a false -Wstringop-overflow in it).
  ImportError(const std::string& file, const std::string& where, const std::string& what);
};

// Bad command-line usage (exit code 2).
class UsageError : public Error {
 public:
  using Error::Error;
};

}  // namespace wavanim
