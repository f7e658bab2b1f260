#include "cairn/render/box_plot.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>

#include "cairn/render/plot.h"

namespace cairn::render {
namespace {

double Quantile(const std::vector<double>& sorted, double p) {
  const double h = p * (sorted.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(sorted.size() - 1, lo + 1);
  return sorted[lo] + (h - lo) * (sorted[hi] - sorted[lo]);
}

const Rgba kPalette[] = {{0.12, 0.47, 0.71}, {1.0, 0.50, 0.05}, {0.17, 0.63, 0.17}, {0.84, 0.15, 0.16},
                         {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29}, {0.89, 0.47, 0.76}, {0.50, 0.50, 0.50},
                         {0.74, 0.74, 0.13}, {0.09, 0.75, 0.81}};

}  // namespace

BoxStats ComputeBoxStats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  BoxStats b;
  b.q1 = Quantile(v, 0.25), b.median = Quantile(v, 0.5), b.q3 = Quantile(v, 0.75);
  const double reach = 1.5 * (b.q3 - b.q1);
  b.whisker_lo = b.q1, b.whisker_hi = b.q3;
  for (double x : v) {
    if (x < b.q1 - reach || x > b.q3 + reach) {
      b.outliers.push_back(x);
      continue;
    }
    b.whisker_lo = std::min(b.whisker_lo, x);
    b.whisker_hi = std::max(b.whisker_hi, x);
  }
  return b;
}

Status WriteBoxPlot(const std::string& stem, const std::string& title, const std::string& y_label,
                    const std::vector<BoxSeries>& series, bool log_y, bool svg) {
  if (series.empty()) return Error{"a box plot needs at least one series"};
  std::vector<BoxStats> stats(series.size());
  std::vector<bool> drawn(series.size(), false);
  double lo = INFINITY, hi = -INFINITY;
  for (size_t k = 0; k < series.size(); ++k) {
    std::vector<double> v;
    for (double x : series[k].values) {
      if (!std::isfinite(x) || (log_y && !(x > 0)))
        return Error{"box plot \"" + title + "\": series " + series[k].label + " has a value that cannot be plotted (" +
                     std::to_string(x) + ")"};
      v.push_back(log_y ? std::log10(x) : x);
    }
    if (v.empty()) continue;
    stats[k] = ComputeBoxStats(v);
    drawn[k] = true;
    lo = std::min(lo, *std::min_element(v.begin(), v.end()));
    hi = std::max(hi, *std::max_element(v.begin(), v.end()));
  }
  if (!(hi >= lo)) lo = 0, hi = 1;
  const double pad = std::max(1e-9, 0.06 * (hi - lo));
  const double n = static_cast<double>(series.size());
  const PlotFrame frame(0, n, lo - pad, hi + pad, std::max(360.0, 110 * n), 420, /*aspect_true=*/false, 30);
  std::vector<std::string> labels;
  for (const auto& s : series) labels.push_back(s.label);
  const std::string axis = log_y ? "log10 of " + y_label : y_label;
  return WritePicture(stem, frame.canvas_width(), frame.canvas_height(), svg, [&](cairo_t* cr) {
    BeginPlot(cr, frame);
    for (size_t k = 0; k < series.size(); ++k) {
      if (!drawn[k]) continue;
      const BoxStats& b = stats[k];
      const Rgba c = kPalette[k % (sizeof kPalette / sizeof kPalette[0])];
      const double x = frame.X(k + 0.5), half = 0.3 * frame.pixels_per_unit_x();
      cairo_set_line_width(cr, 1.5);
      cairo_set_source_rgba(cr, c.r, c.g, c.b, 0.35);
      cairo_rectangle(cr, x - half, frame.Y(b.q3), 2 * half, frame.Y(b.q1) - frame.Y(b.q3));
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, c.r * 0.7, c.g * 0.7, c.b * 0.7);
      cairo_stroke(cr);
      cairo_set_line_width(cr, 2.5);
      cairo_move_to(cr, x - half, frame.Y(b.median));
      cairo_line_to(cr, x + half, frame.Y(b.median));
      cairo_stroke(cr);
      cairo_set_line_width(cr, 1.2);
      for (auto [from, to] : {std::pair{b.q3, b.whisker_hi}, std::pair{b.q1, b.whisker_lo}}) {
        cairo_move_to(cr, x, frame.Y(from));
        cairo_line_to(cr, x, frame.Y(to));
        cairo_move_to(cr, x - half / 2, frame.Y(to));
        cairo_line_to(cr, x + half / 2, frame.Y(to));
        cairo_stroke(cr);
      }
      for (double o : b.outliers) {
        cairo_arc(cr, x, frame.Y(o), 2.5, 0, 2 * M_PI);
        cairo_fill(cr);
      }
    }
    EndPlot(cr, frame, title, "planner", axis, labels);
  });
}

}  // namespace cairn::render
