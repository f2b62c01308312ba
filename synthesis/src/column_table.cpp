#include "wavanim/synthesis/column_table.h"

#include <cmath>
#include <cstdlib>

#include "wavanim/base/error.h"
#include "wavanim/base/text_scanner.h"

namespace wavanim {

int ColumnTable::Column(const std::string& name, const std::string& file) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  throw ImportError(file, "", "no column " + ElideForMessage(name, 80));
}

ColumnTable ParseColumnTable(std::string_view text, const std::string& file_name) {
  ColumnTable t;
  std::size_t line = 0;
  for (std::size_t begin = 0; begin < text.size();) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    std::string_view row = text.substr(begin, end - begin);
    begin = end + 1;
    ++line;
    if (!row.empty() && row.back() == '\r') row.remove_suffix(1);
    if (row.empty() || row.starts_with("//")) continue;
    std::vector<std::string> fields;
    for (std::size_t b = 0;;) {
      const std::size_t c = row.find(',', b);
      fields.emplace_back(row.substr(b, c == std::string_view::npos ? std::string_view::npos : c - b));
      if (c == std::string_view::npos) break;
      b = c + 1;
    }
    if (t.names.empty()) {
      t.names = std::move(fields);
      continue;
    }
    if (fields.size() != t.names.size())
      throw ImportError(file_name, std::to_string(line),
                        "expected " + std::to_string(t.names.size()) + " values, found " + std::to_string(fields.size()));
    std::vector<double> values;
    values.reserve(fields.size());
    for (const std::string& f : fields) {
      char* stop = nullptr;
      const double v = std::strtod(f.c_str(), &stop);
      if (stop == f.c_str() || *stop != '\0' || !std::isfinite(v))
        throw ImportError(file_name, std::to_string(line), "'" + ElideForMessage(f, 40) + "' is not a finite number");
      values.push_back(v);
    }
    t.rows.push_back(std::move(values));
  }
  if (t.rows.empty()) throw ImportError(file_name, "", "no data rows");
  return t;
}

ColumnTable ReadColumnTable(const std::string& path) { return ParseColumnTable(ReadFileBytes(path), path); }

}  // namespace wavanim
