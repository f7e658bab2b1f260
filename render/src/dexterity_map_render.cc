#include "cairn/render/dexterity_map_render.h"

#include <cairo.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "cairn/geometry/polygon.h"
#include "cairn/perception/octomap_quiet.h"
#include "cairn/render/plot.h"

namespace cairn::render {


Status WriteJointMapFiles(const geometry::JointGridMap& m, const std::string& stem, double clip,
                        const std::string& unit_i, const std::string& unit_j) {
  const int ni = m.spec.cells_i, nj = m.spec.cells_j;
  std::ofstream csv(stem + ".csv");
  if (!csv) {
    return Error{"cannot write " + stem + ".csv"};
  }
  csv << "q_i,q_j," << geometry::ToString(m.spec.measure) << ",sigma_ratio\n";
  csv.precision(10);
  double vmax = 0;
  for (int b = 0; b < nj; ++b)
    for (int a = 0; a < ni; ++a) {
      const double qi = m.spec.lo_i + (a + 0.5) * (m.spec.hi_i - m.spec.lo_i) / ni;
      const double qj = m.spec.lo_j + (b + 0.5) * (m.spec.hi_j - m.spec.lo_j) / nj;
      csv << qi << "," << qj << "," << m.value(b, a) << "," << m.sigma_ratio(b, a) << "\n";
      if (std::isfinite(m.value(b, a))) vmax = std::max(vmax, m.value(b, a));
    }
  const bool condition = m.spec.measure == geometry::DexterityMeasure::kConditionNumber;
  // Condition numbers: log scale from 1 (best) to `clip` (worst, and everything beyond it).
  auto goodness = [&](double v) {
    return condition ? 1.0 - std::log(std::clamp(std::isfinite(v) ? v : clip, 1.0, clip)) / std::log(clip)
                     : (vmax > 0 ? v / vmax : 0);
  };
  const PlotFrame f(m.spec.lo_i, m.spec.hi_i, m.spec.lo_j, m.spec.hi_j, 560, 560, false, 210);
  const double ci = (m.spec.hi_i - m.spec.lo_i) / ni, cj = (m.spec.hi_j - m.spec.lo_j) / nj;
  char title[200];
  std::snprintf(title, sizeof title, "%s over joints %d and %d (%d x %d cells)", geometry::ToString(m.spec.measure),
                m.spec.joint_i + 1, m.spec.joint_j + 1, ni, nj);
  const std::string xl = "q" + std::to_string(m.spec.joint_i + 1) + " [" + unit_i + "]";
  const std::string yl = "q" + std::to_string(m.spec.joint_j + 1) + " [" + unit_j + "]";
  return WritePicture(stem, f.canvas_width(), f.canvas_height(), false, [&](cairo_t* cr) {
    BeginPlot(cr, f);
    auto cell = [&](int a, int b) {
      cairo_rectangle(cr, f.X(m.spec.lo_i + a * ci), f.Y(m.spec.lo_j + (b + 1) * cj), ci * f.pixels_per_unit_x() + 0.5,
                      cj * f.pixels_per_unit_y() + 0.5);
    };
    for (int b = 0; b < nj; ++b)
      for (int a = 0; a < ni; ++a) {
        const Rgba c = BlueYellow(goodness(m.value(b, a)));
        cairo_set_source_rgb(cr, c.r, c.g, c.b);
        cell(a, b);
        cairo_fill(cr);
      }
    cairo_set_source_rgb(cr, 0, 0, 0);
    for (auto [a, b] : m.singular_cells) cell(a, b);
    cairo_fill(cr);
    EndPlot(cr, f, title, xl, yl);
    double y = DrawLegend(cr, f, {{LegendMark::kFill, {0, 0, 0, 1}, "singular (curve of 2B/2)"}}, f.top());
    if (condition)
      DrawColorBar(cr, f, [](double t) { return BlueYellow(1 - t); }, 1, clip,
                   "condition number (clipped)", y, true);
    else
      DrawColorBar(cr, f, BlueYellow, 0, vmax, geometry::ToString(m.spec.measure), y);
  });
}

Status WriteReachableSet(const std::vector<geometry::ReachableSample>& samples, double resolution,
                       const std::string& path) {
  // The world map's range: at 1e-9 m every sample fell outside the octree's addressable cube and
  // the tree was written empty (and unreadable) beside a report of 10^7 samples.
  if (!(resolution > 0.001 && resolution < 100))
    return Error{"the reachable-set resolution must be in (0.001, 100) m, got " + geometry::FullPrecision(resolution)};
  const double reach = 32767 * resolution;  // OctoMap's 16-bit keys either side of the origin
  for (const auto& s : samples)
    if (!(s.p_0.cwiseAbs().array() < reach).all())
      return Error{"a reachable point (" + geometry::FullPrecision(s.p_0.x()) + ", " + geometry::FullPrecision(s.p_0.y()) +
                   ", " + geometry::FullPrecision(s.p_0.z()) + ") lies outside the octree's cube of +-" +
                   geometry::FullPrecision(reach) + " m at " + geometry::FullPrecision(resolution) +
                   " m; use a coarser --resolution"};
  octomap::OcTree tree(resolution);
  std::ofstream csv(path + ".csv");
  csv << "x,y,z,value\n";
  for (const auto& s : samples) {
    tree.updateNode(octomap::point3d(s.p_0.x(), s.p_0.y(), s.p_0.z()), true);
    csv << s.p_0.x() << "," << s.p_0.y() << "," << s.p_0.z() << "," << s.value << "\n";
  }
  tree.updateInnerOccupancy();
  bool written;
  {
    perception::detail_quiet::QuietOctoMap quiet;  // OctoMap's " done." would follow our output
    perception::detail_quiet::QuietStderrFd quiet_fd;
    written = tree.writeBinary(path);
  }
  if (!written) {
    return Error{"cannot write " + path};
  }
  if (samples.empty()) return Status();
  const double z0 = samples[0].p_0.z();
  for (const auto& s : samples)
    if (std::abs(s.p_0.z() - z0) > 1e-9) return Status();  // spatial arm: the tree is the answer
  // Planar arm: a 2-D grid of the reachable cells with the best measure in each.
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY, vmax = 0;
  for (const auto& s : samples) {
    x0 = std::min(x0, s.p_0.x()), x1 = std::max(x1, s.p_0.x());
    y0 = std::min(y0, s.p_0.y()), y1 = std::max(y1, s.p_0.y());
    if (std::isfinite(s.value)) vmax = std::max(vmax, s.value);
  }
  const int nx = static_cast<int>((x1 - x0) / resolution) + 1, ny = static_cast<int>((y1 - y0) / resolution) + 1;
  if (nx > 4000 || ny > 4000) return Status();
  std::vector<double> best(static_cast<size_t>(nx) * ny, -1);
  std::vector<int> count(best.size(), 0);
  for (const auto& s : samples) {
    const int i = static_cast<int>((s.p_0.x() - x0) / resolution), j = static_cast<int>((s.p_0.y() - y0) / resolution);
    const size_t k = static_cast<size_t>(j) * nx + i;
    best[k] = std::max(best[k], std::isfinite(s.value) ? s.value : 0.0);
    ++count[k];
  }
  std::ofstream grid(path + ".grid.csv");
  grid << "x,y,samples,best\n";
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const size_t k = static_cast<size_t>(j) * nx + i;
      if (count[k])
        grid << x0 + (i + 0.5) * resolution << "," << y0 + (j + 0.5) * resolution << "," << count[k] << "," << best[k]
             << "\n";
    }
  const PlotFrame f(x0 - resolution, x0 + (nx + 1) * resolution, y0 - resolution, y0 + (ny + 1) * resolution, 600, 600);
  char title[160];
  std::snprintf(title, sizeof title, "reachable set in the base plane z = %.3f m (%zu samples, %.0f mm cells)", z0,
                samples.size(), resolution * 1000);
  return WritePicture(path + ".grid", f.canvas_width(), f.canvas_height(), false, [&](cairo_t* cr) {
    BeginPlot(cr, f);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const size_t k = static_cast<size_t>(j) * nx + i;
        if (!count[k]) continue;
        const Rgba c = BlueYellow(vmax > 0 ? best[k] / vmax : 0);
        cairo_set_source_rgb(cr, c.r, c.g, c.b);
        cairo_rectangle(cr, f.X(x0 + i * resolution), f.Y(y0 + (j + 1) * resolution),
                        resolution * f.pixels_per_unit_x() + 0.5, resolution * f.pixels_per_unit_y() + 0.5);
        cairo_fill(cr);
      }
    EndPlot(cr, f, title, "x [m]", "y [m]");
    const double y = DrawLegend(cr, f, {{LegendMark::kFill, {1, 1, 1, 1}, "not reached"}}, f.top());
    DrawColorBar(cr, f, BlueYellow, 0, vmax, "best value in the cell", y);
  });
}

}  // namespace cairn::render
