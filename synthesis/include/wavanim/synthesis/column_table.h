// A numeric CSV read by column name: the layout of recorded trials such as
// the gaittoolbox IMU and Vicon exports (docs/synthesis.md#sensor-check),
// whose header names every column and whose "//" lines carry metadata.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace wavanim {

struct ColumnTable {
  std::vector<std::string> names;          // the header's fields
  std::vector<std::vector<double>> rows;   // each row has names.size() finite values
  // The index of column `name`; throws ImportError naming `file` without it.
  int Column(const std::string& name, const std::string& file) const;
};

// Throws wavanim::ImportError naming the file and line: a row with the wrong
// number of fields, a field that is not a finite number, no data rows.
ColumnTable ParseColumnTable(std::string_view text, const std::string& file_name);
ColumnTable ReadColumnTable(const std::string& path);

}  // namespace wavanim
