#include "common/status_testing.h"
#include "cairn/render/plot.h"

#include <cairo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <array>
#include <cstdio>
#include <random>
#include <string>

namespace cairn::render {
namespace {

TEST(NiceTicksTest, StepsAreOneTwoOrFiveTimesAPowerOfTenAndCoverTheRange) {
  std::mt19937 rng(1993);
  std::uniform_real_distribution<double> lo(-1000, 1000), span(1e-3, 5000);
  for (int k = 0; k < 500; ++k) {
    const double a = lo(rng), b = a + span(rng);
    const auto t = NiceTicks(a, b, 7);
    ASSERT_GE(t.size(), 3u) << a << " " << b;
    ASSERT_LE(t.size(), 15u) << a << " " << b;
    const double step = t[1] - t[0];
    const double mantissa = step / std::pow(10, std::floor(std::log10(step) + 1e-9));
    EXPECT_TRUE(std::abs(mantissa - 1) < 1e-6 || std::abs(mantissa - 2) < 1e-6 || std::abs(mantissa - 5) < 1e-6)
        << "step " << step;
    for (size_t i = 0; i < t.size(); ++i) {
      EXPECT_GE(t[i], a - step * 1e-6);
      EXPECT_LE(t[i], b + step * 1e-6);
      if (i) {
        EXPECT_NEAR(t[i] - t[i - 1], step, step * 1e-6);
      }
    }
    EXPECT_LT(t.front() - a, step + 1e-9);  // no tick left out at either end
    EXPECT_LT(b - t.back(), step + 1e-9);
  }
  EXPECT_TRUE(NiceTicks(1, 1).empty());
  EXPECT_TRUE(NiceTicks(0, NAN).empty());
}

TEST(PlotFrameTest, AspectTrueFramesScaleBothAxesAlikeAndMapTheCorners) {
  const PlotFrame f(-5, 145, -15, 40, 1100, 3000);
  EXPECT_DOUBLE_EQ(f.pixels_per_unit_x(), f.pixels_per_unit_y());
  EXPECT_NEAR(f.width(), 1100, 1e-9);  // the wide runway fills the width
  EXPECT_DOUBLE_EQ(f.X(-5), f.left());
  EXPECT_NEAR(f.X(145), f.left() + f.width(), 1e-9);
  EXPECT_NEAR(f.Y(-15), f.top() + f.height(), 1e-9);  // y up
  EXPECT_NEAR(f.Y(40), f.top(), 1e-9);
  EXPECT_GT(f.canvas_width(), f.left() + f.width());  // room for the legend
  const PlotFrame stretched(0, 1, 0, 100, 400, 300, false);
  EXPECT_NEAR(stretched.width(), 400, 1e-9);
  EXPECT_NEAR(stretched.height(), 300, 1e-9);
}

// A ring or dot entry after a labelled one: the arc used to begin with a line from where the
// previous label's text ended (drive_end_to_end.png's stray diagonal through "replan point").
// Every pixel between the end of the first label and the ring stays the background.
TEST(PlotTest, LegendMarksDrawNoLineFromThePreviousLabel) {
  const PlotFrame f(0, 10, 0, 5, 400, 400);
  const std::string stem = ::testing::TempDir() + "/legend_test_" + std::to_string(getpid());
  ASSERT_TRUE(cairn::testing::IsOk(WritePicture(stem, f.canvas_width(), f.canvas_height(), false, [&](cairo_t* cr) {
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    DrawLegend(cr, f, {{LegendMark::kLine, {0, 0, 1, 1}, "a long first label here"}, {LegendMark::kRing, {0, 0, 0, 1}, "ring"},
                       {LegendMark::kDot, {0, 0, 0, 1}, "dot"}},
               f.top());
  })));
  cairo_surface_t* png = cairo_image_surface_create_from_png((stem + ".png").c_str());
  ASSERT_EQ(cairo_surface_status(png), CAIRO_STATUS_SUCCESS);
  cairo_surface_flush(png);
  const unsigned char* data = cairo_image_surface_get_data(png);
  const int stride = cairo_image_surface_get_stride(png);
  auto dark = [&](double x, double y) {
    const unsigned char* p = data + static_cast<int>(y) * stride + 4 * static_cast<int>(x);
    return p[0] + p[1] + p[2] < 600;
  };
  // Between the rows of the first two entries (y + 7 + 4 and y + 19 + 7), right of the ring's
  // box (x + 16 .. x + 30) and left of where the first label ends: only a stray line is there.
  int stray = 0;
  const double x = f.side_x(), top = f.top();
  for (double px = x + 40; px < x + 120; px += 1)
    for (double py = top + 15; py < top + 21; py += 1) stray += dark(px, py);
  EXPECT_EQ(stray, 0) << "pixels of a line from the first label to the ring";
  cairo_surface_destroy(png);
}

TEST(PlotTest, APictureHasTheCanvasSizeItsTicksAndItsBackground) {
  const PlotFrame f(0, 10, 0, 5, 400, 400);
  const std::string stem = ::testing::TempDir() + "/plot_test_" + std::to_string(getpid());
  ASSERT_TRUE(cairn::testing::IsOk(WritePicture(stem, f.canvas_width(), f.canvas_height(), true, [&](cairo_t* cr) {
    BeginPlot(cr, f, {0.2, 0.4, 0.6, 1});
    EndPlot(cr, f, "title", "x [m]", "y [m]");
    DrawLegend(cr, f, {{LegendMark::kFill, {1, 0, 0, 1}, "red"}}, f.top());
  })));
  cairo_surface_t* png = cairo_image_surface_create_from_png((stem + ".png").c_str());
  ASSERT_EQ(cairo_surface_status(png), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(png), static_cast<int>(std::ceil(f.canvas_width())));
  EXPECT_EQ(cairo_image_surface_get_height(png), static_cast<int>(std::ceil(f.canvas_height())));
  cairo_surface_flush(png);
  const unsigned char* data = cairo_image_surface_get_data(png);
  const int stride = cairo_image_surface_get_stride(png);
  auto pixel = [&](double x, double y) {  // ARGB32 little endian: B G R A
    const unsigned char* p = data + static_cast<int>(y) * stride + 4 * static_cast<int>(x);
    return std::array<int, 3>{p[2], p[1], p[0]};
  };
  const auto inside = pixel(f.X(5), f.Y(2.5));
  EXPECT_NEAR(inside[0], 51, 2);  // the background asked for
  EXPECT_NEAR(inside[2], 153, 2);
  for (double v : {0.0, 10.0}) {  // a tick mark below the plot at both ends of 0..10
    const auto tick = pixel(std::round(f.X(v)), f.top() + f.height() + 3);
    EXPECT_LT(tick[0] + tick[1] + tick[2], 300) << "no tick at x = " << v;
  }
  int tick_columns = 0;
  for (int x = static_cast<int>(f.left()); x <= static_cast<int>(f.left() + f.width()); ++x) {
    const auto p = pixel(x, f.top() + f.height() + 3);
    tick_columns += p[0] + p[1] + p[2] < 300;
  }
  EXPECT_GE(tick_columns, 3);
  const auto legend = pixel(f.side_x() + 11, f.top() + 7);
  EXPECT_GT(legend[0], 200);
  EXPECT_LT(legend[1], 60);
  cairo_surface_destroy(png);
  std::remove((stem + ".png").c_str());
  std::remove((stem + ".svg").c_str());
}

}  // namespace
}  // namespace cairn::render
