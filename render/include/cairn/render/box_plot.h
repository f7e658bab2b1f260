#pragma once
// Box plots side by side (issue "Planner benchmarks": time and optimality ratio per planner), as
// Planner Arena draws them: the box from the first to the third quartile with the median across
// it, whiskers to the farthest values within 1.5 interquartile ranges, the values beyond as dots.
#include <string>
#include <vector>

#include "cairn/common/result.h"

namespace cairn::render {

struct BoxSeries {
  std::string label;
  std::vector<double> values;
};

struct BoxStats {
  double q1 = 0, median = 0, q3 = 0;
  double whisker_lo = 0, whisker_hi = 0;  // farthest values within 1.5 IQR of the box
  std::vector<double> outliers;
};

/// Quartiles by linear interpolation between order statistics (numpy's default, R's type 7).
/// `values` must be non-empty and finite.
BoxStats ComputeBoxStats(std::vector<double> values);

/// Writes stem.png (and stem.svg): one box per series, labelled under the axis. log_y plots
/// log10 of the values (all must be > 0; the axis label says so). Empty series get no box.
Status WriteBoxPlot(const std::string& stem, const std::string& title, const std::string& y_label,
                    const std::vector<BoxSeries>& series, bool log_y, bool svg = true);

}  // namespace cairn::render
