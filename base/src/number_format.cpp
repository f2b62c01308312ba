#include "wavanim/base/number_format.h"

#include <charconv>
#include <cmath>

namespace wavanim {

void AppendNumber(std::string& out, double value, int significant_digits) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, significant_digits);
  std::string_view text(buffer, static_cast<std::size_t>(result.ptr - buffer));
  if (text == "-0") text = "0";
  out.append(text);
}

void AppendExactNumber(std::string& out, float stored, double scale) {
  const double value = static_cast<double>(stored) / scale;
  char buffer[64];
  for (int digits = 6; digits <= 17; ++digits) {
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, digits);
    double parsed = 0.0;
    std::from_chars(buffer, result.ptr, parsed);
    if (static_cast<float>(parsed * scale) == stored || digits == 17) {
      std::string_view text(buffer, static_cast<std::size_t>(result.ptr - buffer));
      if (text == "-0") text = "0";
      out.append(text);
      return;
    }
  }
}

}  // namespace wavanim
