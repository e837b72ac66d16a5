#pragma once
#include <charconv>
#include <cmath>
#include <string>

namespace shearlab {

// A number in a message: the shortest form that reads back as x, so that an offending
// 0.9999999 is not shown as 1 (and a bound of 1000 as 1000, not 1e+03).
inline std::string format_number(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, x);
  return std::string(b, r.ptr);
}

}  // namespace shearlab
