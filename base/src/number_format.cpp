#include "wavanim/base/number_format.h"

#include <cmath>

#include "floating_chars.h"

namespace wavanim {

void AppendNumber(std::string& out, double value, int significant_digits) {
  char buffer[64];
  const char* end = detail::ToCharsGeneral(buffer, buffer + sizeof buffer, value, significant_digits);
  std::string_view text(buffer, static_cast<std::size_t>(end - buffer));
  if (text == "-0") text = "0";
  out.append(text);
}

void AppendExactNumber(std::string& out, float stored, double scale) {
  const double value = static_cast<double>(stored) / scale;
  char buffer[64];
  for (int digits = 6; digits <= 17; ++digits) {
    const char* end = detail::ToCharsGeneral(buffer, buffer + sizeof buffer, value, digits);
    double parsed = 0.0;
    detail::FromCharsDouble(buffer, end, parsed);
    if (static_cast<float>(parsed * scale) == stored || digits == 17) {
      std::string_view text(buffer, static_cast<std::size_t>(end - buffer));
      if (text == "-0") text = "0";
      out.append(text);
      return;
    }
  }
}

}  // namespace wavanim
