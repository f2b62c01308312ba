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
  // An array is stored one of two ways. Packed (the usual case, and all of an
  // ACL clip's samples): an array of numbers, or of equally long non-empty
  // arrays of numbers, keeps them flat in `numbers`, `row_length` per element
  // (0 when the elements are numbers), 8 bytes a number instead of a node
  // each. Otherwise its elements are nodes in `array`.
  bool packed = false;
  std::size_t row_length = 0;
  std::vector<double> numbers;
  std::vector<int> row_lines;  // the line of each packed row (rows only)
  std::vector<SjsonValue> array;
  // Object members in file order: keys[i] names members[i]. (Two vectors,
  // not a vector of pairs: std::pair cannot hold the incomplete SjsonValue.)
  std::vector<std::string> keys;
  std::vector<SjsonValue> members;
  int line = 0;

  // The member `key` of an object, or nullptr.
  const SjsonValue* Find(std::string_view key) const;
  // The element count of an array (packed or not).
  std::size_t size() const;
  // The line of element i of an array (of the array, for packed numbers).
  int ElementLine(std::size_t i) const;
  // True for an array whose elements are numbers (stored in `numbers`).
  bool IsNumberArray() const { return type == Type::kArray && packed && row_length == 0; }
  // This array as exactly `count` numbers, if it is an array of `count` numbers.
  bool Numbers(std::size_t count, const double** out) const;
  // Element i of an array as exactly `count` numbers, if it is an array of
  // `count` numbers (packed row or packed element); false otherwise.
  bool ElementNumbers(std::size_t i, std::size_t count, const double** out) const;
};

// Caps of the parser: nesting depth, and nodes outside packed number arrays
// (an ACL clip has a few thousand), so that memory stays linear and small.
inline constexpr int kSjsonMaxDepth = 64;
inline constexpr std::size_t kSjsonMaxNodes = 1'000'000;

// Parses a whole document; throws ImportError("file", "line", ...) on bad
// syntax, non-finite numbers, or a document over the caps above. A leading
// UTF-8 byte-order mark is skipped.
SjsonValue ParseSjson(std::string_view text, const std::string& file_name);

}  // namespace wavanim
