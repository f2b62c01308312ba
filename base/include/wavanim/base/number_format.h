// Text formatting of numbers for the text exporters: 7 significant digits
// (float precision), no "-0", locale-independent.
#pragma once

#include <string>

namespace wavanim {

void AppendNumber(std::string& out, double value, int significant_digits = 7);

// Appends stored / scale with the fewest significant digits (at least 6) such
// that a reader computing float(parsed * scale) gets `stored` back exactly.
// Text exporters use it so that export -> import is lossless and values that
// came from a text file print as they were written there ("10.4194", not
// "10.41940021").
void AppendExactNumber(std::string& out, float stored, double scale);

}  // namespace wavanim
