#pragma once
// What every Cairn picture carries (issue "First contact", item 3): axes with ticks in the
// plotted units, aspect-true where both axes are lengths, a title, a legend for each colour and
// marker, and a colour bar on heat maps. Pictures draw their content through a PlotFrame (world
// units -> pixels) and leave the frame, the legend and the bar to these functions. cairo stays a
// forward declaration here.
#include <functional>
#include <string>
#include <vector>

#include "cairn/common/result.h"

typedef struct _cairo cairo_t;  // NOLINT: cairo's own spelling

namespace cairn::render {

struct Rgba {
  double r = 0, g = 0, b = 0, a = 1;
};

/// The rectangle [x0, x1] x [y0, y1] of world (or joint) space shown in a plot area of at most
/// max_width_px x max_height_px, with margins for the axes (left, bottom), the title (top) and
/// the legend / colour bar (right). Aspect-true: one unit is as long on both axes.
class PlotFrame {
 public:
  PlotFrame(double x0, double x1, double y0, double y1, double max_width_px, double max_height_px,
            bool aspect_true = true, double right_margin_px = 200);
  double X(double x) const { return left_ + (x - x0_) * sx_; }
  double Y(double y) const { return top_ + height_ - (y - y0_) * sy_; }
  double pixels_per_unit_x() const { return sx_; }
  double pixels_per_unit_y() const { return sy_; }
  double canvas_width() const { return left_ + width_ + right_; }
  double canvas_height() const { return top_ + height_ + bottom_; }
  double left() const { return left_; }
  double top() const { return top_; }
  double width() const { return width_; }
  double height() const { return height_; }
  double x0() const { return x0_; }
  double x1() const { return x1_; }
  double y0() const { return y0_; }
  double y1() const { return y1_; }
  /// Where the legend and colour bar go (left edge of the right margin).
  double side_x() const { return left_ + width_ + 18; }

 private:
  double x0_, x1_, y0_, y1_;
  double left_ = 64, top_ = 34, bottom_ = 48, right_;
  double width_ = 0, height_ = 0, sx_ = 1, sy_ = 1;
};

/// Paints the whole canvas with `background`, then clips later drawing to the plot area.
void BeginPlot(cairo_t* cr, const PlotFrame& frame, Rgba background = {1, 1, 1, 1});
/// Ends the clip; draws the plot area's border, ticks with labels ("nice" 1-2-5 steps), the axis
/// labels (with units, e.g. "x [m]") and the title above the plot.
/// With `x_categories`, the x axis is a category axis instead: label k under x = k + 0.5.
void EndPlot(cairo_t* cr, const PlotFrame& frame, const std::string& title, const std::string& x_label,
             const std::string& y_label, const std::vector<std::string>& x_categories = {});

enum class LegendMark { kLine, kFill, kDot, kSquare, kRing };
struct LegendEntry {
  LegendMark mark = LegendMark::kFill;
  Rgba color;
  std::string label;
  Rgba outline = {0, 0, 0, 0};  // a kFill entry's border (alpha 0: none)
  double line_width = 2;
};
/// Draws the entries top-down in the right margin from y = `top` px; returns the y below them.
double DrawLegend(cairo_t* cr, const PlotFrame& frame, const std::vector<LegendEntry>& entries, double top);
/// A vertical colour bar in the right margin from y = `top` px: `colormap(t)` for t in [0, 1]
/// maps to values vmin..vmax (logarithmic spacing if `log_scale`), labelled with `label`.
/// Returns the y below it.
double DrawColorBar(cairo_t* cr, const PlotFrame& frame, const std::function<Rgba(double)>& colormap,
                    double vmin, double vmax, const std::string& label, double top, bool log_scale = false);
/// One line of text in the right margin at y = `top`; returns the y below it.
double DrawNote(cairo_t* cr, const PlotFrame& frame, const std::string& text, double top);

/// "Nice" tick values (1, 2 or 5 times a power of ten) covering [lo, hi] with about `target` ticks.
std::vector<double> NiceTicks(double lo, double hi, int target = 7);

/// Calls draw(cr) on a PNG surface and, if `svg`, on an SVG surface of the same size; writes
/// `stem`.png (and `stem`.svg). False and `error` if a file cannot be written.
Status WritePicture(const std::string& stem, double width_px, double height_px, bool svg,
                  const std::function<void(cairo_t*)>& draw);

/// Dark blue (poor, 0) -> yellow (good, 1): the dexterity and workspace heat maps.
Rgba BlueYellow(double t);

}  // namespace cairn::render
