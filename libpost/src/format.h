#pragma once
// Private: numbers as text in tables and messages: 10 significant digits (%.10g), NaN as "nan".
#include <cmath>
#include <cstdio>
#include <string>

namespace sekiryu::post::detail {
inline std::string num(double v) {
  if (std::isnan(v)) return "nan";
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}
}  // namespace sekiryu::post::detail
