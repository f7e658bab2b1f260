#pragma once
// Sample quantiles, one definition everywhere Cairn reports them (benchmarks' p50/p90, summary
// tables): linear interpolation between closest ranks, h = p (n - 1) — Hyndman & Fan's type 7,
// the default of R's quantile(), NumPy's percentile() and Excel's PERCENTILE.INC. With two runs
// a and b < c: p50 = (a + b) / 2 and p90 = a + 0.9 (b - a).
#include <algorithm>
#include <cmath>
#include <vector>

namespace cairn {

/// The p-quantile (p in [0, 1]) of `values`; NaN when empty.
inline double Quantile(std::vector<double> values, double p) {
  if (values.empty()) return NAN;
  std::sort(values.begin(), values.end());
  const double h = std::clamp(p, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

}  // namespace cairn
