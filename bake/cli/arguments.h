// A small command-line parser: positional arguments and --name VALUE options.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "wavanim/base/error.h"
#include "wavanim/bake/imported_clip.h"

namespace wavanim::cli {

class Arguments {
 public:
  // `valued` are options that take a value, `flags` those that do not.
  // "-o" is accepted as "--output". "--help"/"-h" sets help().
  Arguments(const std::vector<std::string>& args, std::set<std::string> valued, std::set<std::string> flags);

  bool help() const { return help_; }
  const std::vector<std::string>& positional() const { return positional_; }
  std::optional<std::string> value(const std::string& name) const;
  bool flag(const std::string& name) const { return flags_set_.count(name) != 0; }
  double number(const std::string& name, double fallback) const;
  // An integer option in [lo, hi]; a UsageError naming the option and the range otherwise.
  int integer(const std::string& name, int fallback, int lo, int hi) const;

 private:
  bool help_ = false;
  std::vector<std::string> positional_;
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_set_;
};

// The import options shared by every command that reads clips:
// --unit, --asf, --amc-fps, --animation, --gltf-fps.
extern const std::set<std::string> kImportOptionNames;
extern const char* kImportOptionsHelp;
ImportOptions ImportOptionsFrom(const Arguments& args);

}  // namespace wavanim::cli
