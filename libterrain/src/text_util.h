#pragma once
// Private: numbers in messages, with enough digits and no trailing noise.
#include <cstdio>
#include <string>

namespace sekiryu::terrain::detail {
inline std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}
}  // namespace sekiryu::terrain::detail
