#include "wavanim/base/text_scanner.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "floating_chars.h"
#include "wavanim/base/error.h"

namespace wavanim {

std::optional<double> ParseFiniteDouble(std::string_view token) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty() || token.front() == '+') return std::nullopt;
  double value = 0.0;
  const auto [end, ec] = detail::FromCharsDouble(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || end != token.data() + token.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<long long> ParseInteger(std::string_view token) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  long long value = 0;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (token.empty() || ec != std::errc() || end != token.data() + token.size()) return std::nullopt;
  return value;
}

std::string ReadFileBytes(const std::string& path, std::uint64_t max_bytes) {
  // Opened first, then checked through the descriptor, so that what is
  // checked is what is read.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw ImportError(path, "", std::string("cannot open file: ") + std::strerror(errno));
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw ImportError(path, "", std::string("cannot read file: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw ImportError(path, "", "is a directory, not a file");
  if (!S_ISREG(st.st_mode)) throw ImportError(path, "", "is not a regular file (a device, pipe or socket)");
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > max_bytes)
    throw ImportError(path, "", "file of " + std::to_string(size) + " bytes is over the input cap of " +
                                    std::to_string(max_bytes) + " bytes (--max-input-mb)");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  std::size_t got = 0;
  while (got < bytes.size()) {
    const ssize_t n = ::read(fd, bytes.data() + got, bytes.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw ImportError(path, "", std::string("read error: ") + std::strerror(errno));
    if (n == 0) break;  // the file shrank while being read
    got += static_cast<std::size_t>(n);
  }
  bytes.resize(got);
  return bytes;
}

std::string_view WithoutByteOrderMark(std::string_view text) {
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.remove_prefix(3);
  return text;
}

TextScanner::TextScanner(std::string_view text, std::string file_name)
    : text_(WithoutByteOrderMark(text)), file_(std::move(file_name)) {}

void TextScanner::SkipSpaces() {
  while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\r')) ++pos_;
}

TextScanner::Token TextScanner::Next() {
  for (;;) {
    SkipSpaces();
    if (pos_ < text_.size() && text_[pos_] == '\n') {
      ++pos_;
      ++line_;
      continue;
    }
    break;
  }
  const std::size_t start = pos_;
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n') break;
    ++pos_;
  }
  return {text_.substr(start, pos_ - start), line_};
}

TextScanner::Token TextScanner::Peek() {
  const std::size_t pos = pos_;
  const int line = line_;
  const Token t = Next();
  pos_ = pos;
  line_ = line;
  return t;
}

bool TextScanner::AtEnd() { return Peek().text.empty(); }

bool TextScanner::MoreOnLine() {
  SkipSpaces();
  return pos_ < text_.size() && text_[pos_] != '\n';
}

TextScanner::Token TextScanner::RestOfLine() {
  SkipSpaces();
  const std::size_t start = pos_;
  while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  std::size_t end = pos_;
  while (end > start && (text_[end - 1] == ' ' || text_[end - 1] == '\t' || text_[end - 1] == '\r')) --end;
  const Token t{text_.substr(start, end - start), line_};
  if (pos_ < text_.size()) {
    ++pos_;
    ++line_;
  }
  return t;
}

TextScanner::Token TextScanner::Expect(std::string_view keyword) {
  const Token t = Next();
  if (t.text != keyword) {
    Fail(t.line, "expected '" + std::string(keyword) + "', found " +
                     (t.text.empty() ? std::string("end of file") : "'" + std::string(t.text) + "'"));
  }
  return t;
}

double TextScanner::ExpectNumber(std::string_view what) {
  const Token t = Next();
  if (t.text.empty()) Fail(t.line, "unexpected end of file, expected " + std::string(what));
  const auto v = ParseFiniteDouble(t.text);
  if (!v) Fail(t.line, "expected " + std::string(what) + " (a finite number), found '" + std::string(t.text) + "'");
  return *v;
}

long long TextScanner::ExpectInteger(std::string_view what) {
  const Token t = Next();
  if (t.text.empty()) Fail(t.line, "unexpected end of file, expected " + std::string(what));
  const auto v = ParseInteger(t.text);
  if (!v) Fail(t.line, "expected " + std::string(what) + " (an integer), found '" + std::string(t.text) + "'");
  return *v;
}

void TextScanner::Fail(int line, const std::string& what) const {
  throw ImportError(file_, std::to_string(line), what);
}

}  // namespace wavanim
