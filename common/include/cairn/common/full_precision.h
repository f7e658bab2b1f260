#pragma once
// A double with round-trip precision (17 significant digits), for error messages that must let a
// failure be reproduced from the message alone (FCL's habit). Header-only; every module may use it.
#include <cstdio>
#include <string>

namespace cairn {

inline std::string FullPrecision(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace cairn
