// Errors of the offline tools. Every message names the file, the place in it
// (line, byte offset or JSON path) and what is wrong, e.g.
//   "walk.bvh:212: expected 96 values in frame 17, found 95"
// The command-line tool prints what() on one line and exits with 1.
#pragma once

#include <stdexcept>
#include <string>

namespace wavanim {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A problem with an input file. `where` is e.g. "12" (a line), "byte 40",
// "nodes[3].children[1]", or empty when the problem is the whole file.
class ImportError : public Error {
 public:
  ImportError(const std::string& file, const std::string& where, const std::string& what)
      : Error(file + (where.empty() ? "" : ":" + where) + ": " + what) {}
};

// Bad command-line usage (exit code 2).
class UsageError : public Error {
 public:
  using Error::Error;
};

}  // namespace wavanim
