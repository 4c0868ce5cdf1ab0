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
// Concatenation without "literal" + std::string temporaries (g++ 12 warns falsely on them
// with -Wrestrict at -O3).
template <class... A>
std::string cat(const A&... a) {
  std::string r;
  (r += ... += a);
  return r;
}
}  // namespace sekiryu::terrain::detail
