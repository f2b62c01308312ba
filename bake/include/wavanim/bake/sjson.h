// A reader for SJSON ("simplified JSON", the text format of ACL clips):
// JSON plus unquoted keys, '=' as well as ':' between key and value, optional
// commas, `//` and `/* */` comments, and an implicit object at the top level.
// Every value records its line, so errors can name "file:line".
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace wavanim {

struct SjsonValue {
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject } type = Type::kNull;
  bool boolean = false;
  double number = 0.0;
  std::string string;
  std::vector<SjsonValue> array;
  // Object members in file order: keys[i] names members[i]. (Two vectors,
  // not a vector of pairs: std::pair cannot hold the incomplete SjsonValue.)
  std::vector<std::string> keys;
  std::vector<SjsonValue> members;
  int line = 0;

  // The member `key` of an object, or nullptr.
  const SjsonValue* Find(std::string_view key) const;
};

// Parses a whole document; throws ImportError("file", "line", ...) on bad
// syntax, non-finite numbers, or nesting deeper than 64 levels.
SjsonValue ParseSjson(std::string_view text, const std::string& file_name);

}  // namespace wavanim
