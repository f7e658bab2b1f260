#include "cairn/render/plot.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace cairn::render {
namespace {

constexpr double kFontSize = 12;

void SetColor(cairo_t* cr, Rgba c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

void Font(cairo_t* cr, double size = kFontSize) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double TextWidth(cairo_t* cr, const std::string& s) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

// Shortest label that tells neighbouring ticks apart (step 0.25 -> two decimals).
std::string TickLabel(double v, double step) {
  int decimals = 0;
  while (decimals < 6 && std::abs(step * std::pow(10, decimals) - std::round(step * std::pow(10, decimals))) > 1e-6)
    ++decimals;
  if (std::abs(v) < step * 1e-9) v = 0;  // no "-0"
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

PlotFrame::PlotFrame(double x0, double x1, double y0, double y1, double max_width_px, double max_height_px,
                     bool aspect_true, double right_margin_px)
    : x0_(x0), x1_(x1), y0_(y0), y1_(y1), right_(right_margin_px) {
  if (!(x1_ > x0_)) x1_ = x0_ + 1;
  if (!(y1_ > y0_)) y1_ = y0_ + 1;
  const double dx = x1_ - x0_, dy = y1_ - y0_;
  if (aspect_true) {
    const double s = std::min(max_width_px / dx, max_height_px / dy);
    sx_ = sy_ = s;
  } else {
    sx_ = max_width_px / dx;
    sy_ = max_height_px / dy;
  }
  width_ = dx * sx_;
  height_ = dy * sy_;
}

std::vector<double> NiceTicks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  target = std::max(2, target);
  // The 1-2-5 step whose tick count is nearest the target (ties: the larger step).
  const double p = std::pow(10, std::floor(std::log10((hi - lo) / target)));
  double step = p, best = 1e300;
  for (double decade : {p / 10, p, p * 10})
    for (double m : {5.0, 2.0, 1.0}) {
      const double st = m * decade;
      const double count = std::floor(hi / st + 1e-9) - std::ceil(lo / st - 1e-9) + 1;
      if (std::abs(count - target) < best - 1e-9) best = std::abs(count - target), step = st;
    }
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) ticks.push_back(v);
  return ticks;
}

void BeginPlot(cairo_t* cr, const PlotFrame& f, Rgba background) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  SetColor(cr, background);
  cairo_rectangle(cr, f.left(), f.top(), f.width(), f.height());
  cairo_fill(cr);
  cairo_save(cr);
  cairo_rectangle(cr, f.left(), f.top(), f.width(), f.height());
  cairo_clip(cr);
}

void EndPlot(cairo_t* cr, const PlotFrame& f, const std::string& title, const std::string& x_label,
             const std::string& y_label, const std::vector<std::string>& x_categories) {
  cairo_restore(cr);
  cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, f.left() + 0.5, f.top() + 0.5, f.width() - 1, f.height() - 1);
  cairo_stroke(cr);
  Font(cr);
  const auto xt = NiceTicks(f.x0(), f.x1(), std::max(3, static_cast<int>(f.width() / 90)));
  const auto yt = NiceTicks(f.y0(), f.y1(), std::max(3, static_cast<int>(f.height() / 60)));
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1, ystep = yt.size() > 1 ? yt[1] - yt[0] : 1;
  for (size_t k = 0; k < x_categories.size(); ++k) {
    const double x = std::round(f.X(k + 0.5)) + 0.5, y = f.top() + f.height();
    cairo_move_to(cr, x, y);
    cairo_line_to(cr, x, y + 5);
    cairo_stroke(cr);
    cairo_move_to(cr, x - TextWidth(cr, x_categories[k]) / 2, y + 18);
    cairo_show_text(cr, x_categories[k].c_str());
  }
  for (double v : x_categories.empty() ? xt : std::vector<double>{}) {
    const double x = std::round(f.X(v)) + 0.5, y = f.top() + f.height();
    cairo_move_to(cr, x, y);
    cairo_line_to(cr, x, y + 5);
    cairo_stroke(cr);
    const std::string s = TickLabel(v, xstep);
    cairo_move_to(cr, x - TextWidth(cr, s) / 2, y + 18);
    cairo_show_text(cr, s.c_str());
  }
  for (double v : yt) {
    const double y = std::round(f.Y(v)) + 0.5, x = f.left();
    cairo_move_to(cr, x - 5, y);
    cairo_line_to(cr, x, y);
    cairo_stroke(cr);
    const std::string s = TickLabel(v, ystep);
    cairo_move_to(cr, x - 8 - TextWidth(cr, s), y + 4);
    cairo_show_text(cr, s.c_str());
  }
  cairo_move_to(cr, f.left() + f.width() / 2 - TextWidth(cr, x_label) / 2, f.top() + f.height() + 38);
  cairo_show_text(cr, x_label.c_str());
  cairo_save(cr);
  cairo_move_to(cr, 16, f.top() + f.height() / 2 + TextWidth(cr, y_label) / 2);
  cairo_rotate(cr, -M_PI / 2);
  cairo_show_text(cr, y_label.c_str());
  cairo_restore(cr);
  Font(cr, 14);
  cairo_move_to(cr, f.left(), 22);
  cairo_show_text(cr, title.c_str());
}

double DrawLegend(cairo_t* cr, const PlotFrame& f, const std::vector<LegendEntry>& entries, double top) {
  Font(cr);
  const double x = f.side_x();
  double y = top;
  for (const auto& e : entries) {
    const double cy = y + 7;
    // show_text leaves a current point at the end of the previous label: without a new path an
    // arc (kDot, kRing) starts with a line from there, the stray diagonal through "replan point".
    cairo_new_path(cr);
    switch (e.mark) {
      case LegendMark::kLine:
        SetColor(cr, e.color);
        cairo_set_line_width(cr, e.line_width);
        cairo_move_to(cr, x, cy);
        cairo_line_to(cr, x + 22, cy);
        cairo_stroke(cr);
        break;
      case LegendMark::kFill:
        cairo_rectangle(cr, x, cy - 6, 22, 12);
        SetColor(cr, e.color);
        cairo_fill_preserve(cr);
        SetColor(cr, e.outline.a > 0 ? e.outline : Rgba{0.5, 0.5, 0.5, 1});
        cairo_set_line_width(cr, 1);
        cairo_stroke(cr);
        break;
      case LegendMark::kDot:
        cairo_arc(cr, x + 11, cy, 5, 0, 2 * M_PI);
        SetColor(cr, e.color);
        cairo_fill(cr);
        break;
      case LegendMark::kSquare:
        cairo_rectangle(cr, x + 6, cy - 5, 10, 10);
        SetColor(cr, e.color);
        cairo_fill(cr);
        break;
      case LegendMark::kRing:
        cairo_arc(cr, x + 11, cy, 5, 0, 2 * M_PI);
        SetColor(cr, e.color);
        cairo_set_line_width(cr, 2);
        cairo_stroke(cr);
        break;
    }
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_move_to(cr, x + 30, cy + 4);
    cairo_show_text(cr, e.label.c_str());
    y += 19;
  }
  return y + 6;
}

double DrawColorBar(cairo_t* cr, const PlotFrame& f, const std::function<Rgba(double)>& colormap, double vmin,
                    double vmax, const std::string& label, double top, bool log_scale) {
  Font(cr);
  const double x = f.side_x(), w = 18;
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_move_to(cr, x, top + 10);
  cairo_show_text(cr, label.c_str());
  const double y0 = top + 20, h = std::clamp(f.height() - (y0 - f.top()) - 10, 80.0, 260.0);
  const int steps = 128;
  for (int k = 0; k < steps; ++k) {
    const double t = (k + 0.5) / steps;
    SetColor(cr, colormap(t));
    cairo_rectangle(cr, x, y0 + h * (1 - static_cast<double>(k + 1) / steps), w, h / steps + 0.5);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, x + 0.5, y0 + 0.5, w, h);
  cairo_stroke(cr);
  if (!(vmax > vmin)) vmax = vmin + 1;
  const bool use_log = log_scale && vmin > 0;
  const double lo = use_log ? std::log10(vmin) : vmin, hi = use_log ? std::log10(vmax) : vmax;
  auto ticks = NiceTicks(lo, hi, 5);
  if (use_log) {  // whole decades, else the two ends
    std::vector<double> decades;
    for (double d = std::ceil(lo - 1e-9); d <= hi + 1e-9; d += 1) decades.push_back(d);
    ticks = decades.size() >= 2 ? decades : std::vector<double>{lo, hi};
  }
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1;
  for (double v : ticks) {
    const double y = y0 + h * (1 - (v - lo) / (hi - lo));
    cairo_move_to(cr, x + w, y);
    cairo_line_to(cr, x + w + 4, y);
    cairo_stroke(cr);
    char buf[64];
    if (use_log) std::snprintf(buf, sizeof buf, "%g", std::pow(10, v));
    const std::string s = use_log ? std::string(buf) : TickLabel(v, step);
    cairo_move_to(cr, x + w + 7, y + 4);
    cairo_show_text(cr, s.c_str());
  }
  return y0 + h + 14;
}

double DrawNote(cairo_t* cr, const PlotFrame& f, const std::string& text, double top) {
  Font(cr, 11);
  cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
  cairo_move_to(cr, f.side_x(), top + 10);
  cairo_show_text(cr, text.c_str());
  return top + 16;
}

Status WritePicture(const std::string& stem, double width_px, double height_px, bool svg,
                  const std::function<void(cairo_t*)>& draw) {
  cairo_surface_t* png = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, static_cast<int>(std::ceil(width_px)),
                                                    static_cast<int>(std::ceil(height_px)));
  cairo_t* cr = cairo_create(png);
  draw(cr);
  cairo_destroy(cr);
  bool ok = cairo_surface_write_to_png(png, (stem + ".png").c_str()) == CAIRO_STATUS_SUCCESS;
  cairo_surface_destroy(png);
  if (svg) {
    cairo_surface_t* s = cairo_svg_surface_create((stem + ".svg").c_str(), width_px, height_px);
    cr = cairo_create(s);
    draw(cr);
    cairo_destroy(cr);
    cairo_surface_finish(s);
    ok = ok && cairo_surface_status(s) == CAIRO_STATUS_SUCCESS;
    cairo_surface_destroy(s);
  }
  if (!ok) return Error{"cannot write " + stem + (svg ? ".png/.svg" : ".png")};
  return Status();
}

Rgba BlueYellow(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return {t, 0.2 + 0.7 * t, 0.6 * (1 - t) + 0.1, 1};
}

}  // namespace cairn::render
