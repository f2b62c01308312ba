#include "wavanim/bake/sjson.h"

#include <cmath>

#include "wavanim/base/error.h"
#include "wavanim/base/text_scanner.h"

namespace wavanim {

namespace {


class SjsonParser {
 public:
  SjsonParser(std::string_view text, const std::string& file) : text_(WithoutByteOrderMark(text)), file_(file) {}

  SjsonValue Document() {
    SjsonValue root;
    root.type = SjsonValue::Type::kObject;
    root.line = 1;
    Members(root, /*closing=*/'\0', 0);
    return root;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const { throw ImportError(file_, std::to_string(line_), what); }

  void SkipSpaceAndComments() {
    for (;;) {
      while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\r' ||
                                     text_[pos_] == '\n' || text_[pos_] == ',')) {
        if (text_[pos_] == '\n') ++line_;
        ++pos_;
      }
      if (pos_ + 1 < text_.size() && text_[pos_] == '/' && text_[pos_ + 1] == '/') {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else if (pos_ + 1 < text_.size() && text_[pos_] == '/' && text_[pos_ + 1] == '*') {
        const std::size_t end = text_.find("*/", pos_ + 2);
        if (end == std::string_view::npos) Fail("unterminated /* comment");
        for (std::size_t i = pos_; i < end; ++i) line_ += text_[i] == '\n';
        pos_ = end + 2;
      } else {
        return;
      }
    }
  }

  // Members until `closing` ('}' or end of input for the top level).
  void Members(SjsonValue& object, char closing, int depth) {
    for (;;) {
      SkipSpaceAndComments();
      if (pos_ >= text_.size()) {
        if (closing) Fail("unexpected end of file: missing '}'");
        return;
      }
      if (text_[pos_] == closing) {
        ++pos_;
        return;
      }
      std::string key = Key();
      SkipSpaceAndComments();
      if (pos_ >= text_.size() || (text_[pos_] != '=' && text_[pos_] != ':'))
        Fail("expected '=' after key '" + key + "'");
      ++pos_;
      SjsonValue value = Value(depth + 1);
      CountNode();
      object.keys.push_back(std::move(key));
      object.members.push_back(std::move(value));
    }
  }

  std::string Key() {
    if (text_[pos_] == '"') return String();
    const std::size_t start = pos_;
    while (pos_ < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_')) ++pos_;
    if (pos_ == start) Fail(std::string("expected a key, found '") + text_[pos_] + "'");
    return std::string(text_.substr(start, pos_ - start));
  }

  std::string String() {
    ++pos_;  // opening quote
    std::string out;
    while (pos_ < text_.size() && text_[pos_] != '"') {
      char c = text_[pos_++];
      if (c == '\n') Fail("line break inside a string");
      if (c == '\\') {
        if (pos_ >= text_.size()) break;
        const char e = text_[pos_++];
        c = e == 'n' ? '\n' : e == 't' ? '\t' : e;
      }
      out += c;
    }
    if (pos_ >= text_.size()) Fail("unterminated string");
    ++pos_;
    return out;
  }

  // Adds element `e` to array `a`, keeping `a` packed while it can be.
  void Append(SjsonValue& a, SjsonValue e) {
    if (a.packed) {
      const bool empty = a.numbers.empty();
      if (e.type == SjsonValue::Type::kNumber && (empty || a.row_length == 0)) {
        a.numbers.push_back(e.number);
        return;
      }
      if (e.IsNumberArray() && !e.numbers.empty() && (empty || a.row_length == e.numbers.size())) {
        a.row_length = e.numbers.size();
        a.numbers.insert(a.numbers.end(), e.numbers.begin(), e.numbers.end());
        a.row_lines.push_back(e.line);
        return;
      }
      Unpack(a);
    }
    CountNode();
    a.array.push_back(std::move(e));
  }

  // Turns a packed array into one of nodes (its elements then mix types).
  void Unpack(SjsonValue& a) {
    const std::size_t n = a.size();
    a.array.reserve(n + 1);
    for (std::size_t i = 0; i < n; ++i) {
      CountNode();
      SjsonValue e;
      e.line = a.ElementLine(i);
      if (a.row_length == 0) {
        e.type = SjsonValue::Type::kNumber;
        e.number = a.numbers[i];
      } else {
        e.type = SjsonValue::Type::kArray;
        e.packed = true;
        e.numbers.assign(a.numbers.begin() + static_cast<std::ptrdiff_t>(i * a.row_length),
                         a.numbers.begin() + static_cast<std::ptrdiff_t>((i + 1) * a.row_length));
      }
      a.array.push_back(std::move(e));
    }
    a.packed = false;
    a.row_length = 0;
    a.numbers.clear();
    a.numbers.shrink_to_fit();
    a.row_lines.clear();
    a.row_lines.shrink_to_fit();
  }

  void CountNode() {
    if (++nodes_ > kSjsonMaxNodes)
      Fail("more than " + std::to_string(kSjsonMaxNodes) + " values outside number arrays: not an ACL clip");
  }

  SjsonValue Value(int depth) {
    if (depth > kSjsonMaxDepth) Fail("nesting deeper than " + std::to_string(kSjsonMaxDepth) + " levels");
    SkipSpaceAndComments();
    if (pos_ >= text_.size()) Fail("unexpected end of file: expected a value");
    SjsonValue v;
    v.line = line_;
    const char c = text_[pos_];
    if (c == '{') {
      ++pos_;
      v.type = SjsonValue::Type::kObject;
      Members(v, '}', depth);
    } else if (c == '[') {
      ++pos_;
      v.type = SjsonValue::Type::kArray;
      v.packed = true;
      for (;;) {
        SkipSpaceAndComments();
        if (pos_ >= text_.size()) Fail("unexpected end of file: missing ']'");
        if (text_[pos_] == ']') {
          ++pos_;
          break;
        }
        Append(v, Value(depth + 1));
      }
    } else if (c == '"') {
      v.type = SjsonValue::Type::kString;
      v.string = String();
    } else {
      const std::size_t start = pos_;
      while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_])) && text_[pos_] != ',' &&
             text_[pos_] != ']' && text_[pos_] != '}')
        ++pos_;
      const std::string_view word = text_.substr(start, pos_ - start);
      if (word == "true" || word == "false") {
        v.type = SjsonValue::Type::kBool;
        v.boolean = word == "true";
      } else if (word == "null") {
        v.type = SjsonValue::Type::kNull;
      } else {
        const auto number = ParseFiniteDouble(word);
        if (!number) Fail("expected a value, found '" + std::string(word.substr(0, 40)) + "'");
        v.type = SjsonValue::Type::kNumber;
        v.number = *number;
      }
    }
    return v;
  }

  std::string_view text_;
  const std::string& file_;
  std::size_t pos_ = 0;
  int line_ = 1;
  std::size_t nodes_ = 0;  // nodes outside packed arrays
};

}  // namespace

const SjsonValue* SjsonValue::Find(std::string_view key) const {
  for (std::size_t i = 0; i < keys.size(); ++i)
    if (keys[i] == key) return &members[i];
  return nullptr;
}

std::size_t SjsonValue::size() const {
  if (!packed) return array.size();
  return row_length == 0 ? numbers.size() : numbers.size() / row_length;
}

int SjsonValue::ElementLine(std::size_t i) const {
  if (!packed) return i < array.size() ? array[i].line : line;
  return row_length > 0 && i < row_lines.size() ? row_lines[i] : line;
}

bool SjsonValue::ElementNumbers(std::size_t i, std::size_t count, const double** out) const {
  if (type != Type::kArray || i >= size()) return false;
  if (packed) {
    if (row_length != count || count == 0) return false;
    *out = numbers.data() + i * count;
    return true;
  }
  return array[i].Numbers(count, out);
}

bool SjsonValue::Numbers(std::size_t count, const double** out) const {
  if (!IsNumberArray() || numbers.size() != count) return false;
  *out = numbers.data();
  return true;
}

SjsonValue ParseSjson(std::string_view text, const std::string& file_name) { return SjsonParser(text, file_name).Document(); }

}  // namespace wavanim
