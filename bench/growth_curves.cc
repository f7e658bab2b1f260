// Growth curves (issue "Performance as users see it", item 4): how the cost of Cairn's main jobs
// grows with the work, for someone sizing a site map or a crater field. One run measures:
//   - visibility graph build and query vs obstacle vertices (10-gons at constant density, the
//     fields of visibility_graph_bench, 100 -> 100,000 vertices);
//   - map insertion time and tree memory vs points (OctoMap's scan.dat, 88 k points, inserted
//     again from origins 5 m apart along a line — a vehicle driving on — 10^4 -> 10^7 points);
//   - Stewart trajectory checks vs trajectory length (control samples at 50 ms);
//   - crater-path planning vs field size: the exact planner (growth + graph + query) and OMPL's
//     RRTConnect to its first solution on the same grown obstacles.
// Output: DIR/growth.csv (series, n, value), DIR/growth_time.png and DIR/growth_memory.png (log-log,
// with the fitted exponents in the legends), and a Markdown table on stdout with each series'
// exponent: the least-squares slope of log(value) on log(n) over the points above a floor (1 ms for
// builds and insertions, 1 us for queries, 10 us for Stewart checks: below it fixed costs dominate).
#include <cairo.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "cairn/geometry/obstacle_growth.h"
#include "cairn/geometry/stewart.h"
#include "cairn/perception/point_cloud_io.h"
#include "cairn/perception/world_model.h"
#include "cairn/planning/path_planner.h"
#include "cairn/planning/sampling_planner.h"
#include "cairn/planning/visibility_graph.h"
#include "cairn/render/plot.h"
#include "common/random_field.h"

namespace cairn {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[v.size() / 2];
}

struct Series {
  Series(std::string name_, std::string unit_, std::string n_unit_, bool memory_ = false, double fit_floor_ = 1e-3)
      : name(std::move(name_)), unit(std::move(unit_)), n_unit(std::move(n_unit_)), memory(memory_), fit_floor(fit_floor_) {}
  std::string name, unit, n_unit;
  std::vector<std::pair<double, double>> points;  // (n, value)
  bool memory = false;
  double fit_floor = 1e-3;  // points below it stay out of the fit (timer noise, fixed costs)
};

// Least-squares slope of log(value) on log(n), over points whose value is at least `floor`
// (timer noise and fixed costs dominate below it).
double Exponent(const Series& s) {
  const double floor = s.fit_floor;
  std::vector<std::pair<double, double>> p;
  for (const auto& [n, v] : s.points)
    if (v >= floor && n > 0) p.emplace_back(std::log(n), std::log(v));
  if (p.size() < 2) return NAN;
  double mx = 0, my = 0;
  for (const auto& [x, y] : p) mx += x, my += y;
  mx /= p.size(), my /= p.size();
  double sxy = 0, sxx = 0;
  for (const auto& [x, y] : p) sxy += (x - mx) * (y - my), sxx += (x - mx) * (x - mx);
  return sxy / sxx;
}

std::vector<geometry::PolygonWithHoles> TenGonField(int vertices) {
  const int polygons = std::max(1, vertices / 10);
  const double size = 12.0 * std::sqrt(static_cast<double>(polygons));
  return geometry::UnionPolygons(testing::RandomCraterField(1000 + vertices, polygons, size, 1.0, 3.0, 10, 10));
}

void VisibilityGraphSeries(std::vector<Series>* out, int max_vertices) {
  Series build{"visibility graph build", "s", "obstacle vertices"};
  Series query{"visibility graph query", "s", "obstacle vertices", false, 1e-6};
  // The same build without occlusion culling, the state before it, as the same-run peer; its
  // edges must be the same.
  Series plain_build{"visibility graph build, no occlusion culling", "s", "obstacle vertices"};
  static_cast<void>(planning::VisibilityGraph{planning::ObstacleMap(TenGonField(100))});  // threads, allocator warm
  for (int v : {100, 300, 1000, 3000, 10000, 30000, 100000}) {
    if (v > max_vertices) break;
    const auto field = TenGonField(v);
    const auto t0 = Clock::now();
    const planning::VisibilityGraph graph{planning::ObstacleMap(field)};
    const double t_build = SecondsSince(t0);
    const int n = graph.map().num_vertices();
    build.points.emplace_back(n, t_build);
    planning::VisibilityGraphOptions plain;
    plain.occlusion_culling = false;
    const auto t1 = Clock::now();
    const planning::VisibilityGraph plain_graph(planning::ObstacleMap(field), plain);
    const double t_plain = SecondsSince(t1);
    plain_build.points.emplace_back(n, t_plain);
    if (plain_graph.Edges() != graph.Edges()) {
      std::fprintf(stderr, "visibility graph: %d vertices: occlusion culling changed the edges\n", n);
      std::exit(1);
    }
    const double size = 12.0 * std::sqrt(std::max(1.0, v / 10.0));
    std::mt19937 rng(v);
    std::uniform_real_distribution<double> u(0, size);
    std::vector<double> times;
    while (times.size() < 11) {
      const geometry::Vec2 a{u(rng), u(rng)}, b{u(rng), u(rng)};
      if (graph.map().Contains(a) || graph.map().Contains(b)) continue;
      const auto q0 = Clock::now();
      static_cast<void>(graph.Query(a, b));
      times.push_back(SecondsSince(q0));
    }
    query.points.emplace_back(n, Median(times));
    std::fprintf(stderr, "visibility graph: %d vertices, %d edges, build %.3f s (no culling %.3f s, %.2fx), query %.6f s\n",
                 n, graph.num_edges(), t_build, t_plain, t_plain / t_build, Median(times));
  }
  out->push_back(build);
  out->push_back(plain_build);
  out->push_back(query);
}

void MapSeries(std::vector<Series>* out, double max_points) {
  auto scan = perception::ReadPointCloud(std::string(CAIRN_SOURCE_DIR) + "/data/external/octomap/scan.dat.bz2");
  if (!scan) {
    std::fprintf(stderr, "%s\n", scan.message().c_str());
    return;
  }
  Series time{"map insertion (10 cm)", "s", "points"}, memory{"map tree memory (10 cm)", "MB", "points", true, 0};
  for (double target : {1e4, 1e5, 1e6, 1e7}) {
    if (target > max_points) break;
    perception::WorldModel map(0.1);
    double inserted = 0, seconds = 0;
    for (int k = 0; inserted < target; ++k) {
      const size_t take = std::min(scan->size(), static_cast<size_t>(target - inserted));
      std::vector<Eigen::Vector3d> cloud(scan->begin(), scan->begin() + take);
      const Eigen::Vector3d origin(5.0 * k, 0, 0);
      for (auto& p : cloud) p += origin;
      const auto t0 = Clock::now();
      static_cast<void>(map.InsertPointCloud(cloud, origin));
      seconds += SecondsSince(t0);
      inserted += take;
    }
    time.points.emplace_back(inserted, seconds);
    memory.points.emplace_back(inserted, map.Stats().memory_bytes / 1e6);
    std::fprintf(stderr, "map: %.0f points, %.3f s, %.1f MB\n", inserted, seconds, map.Stats().memory_bytes / 1e6);
  }
  out->push_back(time);
  out->push_back(memory);
}

void StewartSeries(std::vector<Series>* out) {
  const geometry::StewartPlatform platform = geometry::SpaceEmulatorPlatform();
  Series s{"Stewart trajectory check", "s", "control samples", false, 1e-5};
  for (int samples : {10, 100, 1000, 10000, 100000}) {
    geometry::PlatformTrajectory trajectory;
    trajectory.from.p_BP = Eigen::Vector3d(0, 0, 1.78308);
    trajectory.to.p_BP = Eigen::Vector3d(0.05, -0.03, 1.80);
    trajectory.duration = samples * trajectory.period;
    trajectory.accel_time = trajectory.duration / 4;
    std::vector<double> times;
    for (int r = 0; r < 3; ++r) {
      const auto t0 = Clock::now();
      const auto check = geometry::CheckTrajectory(platform, trajectory);
      times.push_back(SecondsSince(t0));
      if (!check.feasible) std::fprintf(stderr, "stewart: the trajectory of %d samples is not feasible\n", samples);
    }
    s.points.emplace_back(samples, Median(times));
  }
  out->push_back(s);
}

void PlannerSeries(std::vector<Series>* out, int max_vertices) {
  Series exact{"crater path, exact (grow + graph + query)", "s", "crater vertices"};
  Series rrt{"crater path, RRTConnect first solution", "s", "crater vertices"};
  for (int v : {100, 300, 1000, 3000, 10000}) {
    if (v > max_vertices) break;
    const int count = v / 8;
    const double side = 10.0 * std::sqrt(static_cast<double>(count));
    const auto craters = testing::RandomCraterField(7 + v, count, side, 1.5, 4.0, 8, 8);
    const geometry::Vec2 start{-2, -2}, goal{side + 2, side + 2};
    const auto t0 = Clock::now();
    const planning::PreparedWorld world(craters, {0.6, 0.02});
    const planning::PathResult path = world.Query(start, goal);
    const double t_exact = SecondsSince(t0);
    if (path.status != QueryStatus::kOk) continue;
    exact.points.emplace_back(v, t_exact);
    planning::SamplingPlannerOptions o;
    o.time_limit = 30;
    std::vector<double> times;
    for (unsigned seed = 1; seed <= 5; ++seed) {
      o.seed = seed;
      const auto r0 = Clock::now();
      const auto r = planning::PlanWithOmpl(world.graph().map(), start, goal, o);
      if (r.status == QueryStatus::kOk) times.push_back(SecondsSince(r0));
    }
    if (!times.empty()) rrt.points.emplace_back(v, Median(times));
    std::fprintf(stderr, "planners: %d vertices, exact %.4f s, RRTConnect %.4f s\n", v, t_exact, Median(times));
  }
  out->push_back(exact);
  out->push_back(rrt);
}

const render::Rgba kColors[] = {{0.12, 0.47, 0.71}, {1.0, 0.50, 0.05}, {0.17, 0.63, 0.17}, {0.84, 0.15, 0.16},
                                {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29}, {0.89, 0.47, 0.76}, {0.50, 0.50, 0.50}};

Status Plot(const std::string& stem, const std::vector<const Series*>& series, const std::string& y_label) {
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const Series* s : series)
    for (const auto& [n, v] : s->points)
      if (n > 0 && v > 0) {
        x0 = std::min(x0, std::log10(n)), x1 = std::max(x1, std::log10(n));
        y0 = std::min(y0, std::log10(v)), y1 = std::max(y1, std::log10(v));
      }
  const render::PlotFrame frame(std::floor(x0), std::ceil(x1), std::floor(y0), std::ceil(y1), 640, 440, false, 560);
  return render::WritePicture(stem, frame.canvas_width(), frame.canvas_height(), true, [&](cairo_t* cr) {
    render::BeginPlot(cr, frame);
    std::vector<render::LegendEntry> legend;
    for (size_t k = 0; k < series.size(); ++k) {
      const render::Rgba c = kColors[k % 8];
      cairo_set_source_rgb(cr, c.r, c.g, c.b);
      cairo_set_line_width(cr, 2);
      bool first = true;
      for (const auto& [n, v] : series[k]->points) {
        if (!(n > 0 && v > 0)) continue;
        const double x = frame.X(std::log10(n)), y = frame.Y(std::log10(v));
        first ? cairo_move_to(cr, x, y) : cairo_line_to(cr, x, y);
        first = false;
      }
      cairo_stroke(cr);
      for (const auto& [n, v] : series[k]->points) {
        if (!(n > 0 && v > 0)) continue;
        cairo_arc(cr, frame.X(std::log10(n)), frame.Y(std::log10(v)), 3.5, 0, 2 * M_PI);
        cairo_fill(cr);
      }
      char label[200];
      std::snprintf(label, sizeof label, "%s: n^%.2f (n = %s)", series[k]->name.c_str(), Exponent(*series[k]),
                    series[k]->n_unit.c_str());
      legend.push_back({render::LegendMark::kLine, c, label});
    }
    render::EndPlot(cr, frame, "Cairn growth curves (log-log)", "log10 n", y_label);
    render::DrawLegend(cr, frame, legend, frame.top());
  });
}

}  // namespace
}  // namespace cairn

int main(int argc, char** argv) {
  using namespace cairn;
  std::string out = "out/growth";
  int max_vertices = 100000;
  double max_points = 1e7;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--quick") max_vertices = 3000, max_points = 1e6;  // a minute instead of several
    else if (a == "--max-vertices" && i + 1 < argc) max_vertices = std::atoi(argv[++i]);
    else if (a == "--max-points" && i + 1 < argc) max_points = std::atof(argv[++i]);
    else {
      std::fprintf(stderr, "usage: growth_curves [--out DIR] [--quick] [--max-vertices N] [--max-points N]\n");
      return 2;
    }
  }
  std::filesystem::create_directories(out);
  std::vector<Series> series;
  VisibilityGraphSeries(&series, max_vertices);
  PlannerSeries(&series, std::min(max_vertices, 10000));
  StewartSeries(&series);
  MapSeries(&series, max_points);
  std::ofstream csv(out + "/growth.csv");
  csv << "series,n,value,unit\n";
  csv.precision(10);
  std::printf("| series | n | values | fitted exponent |\n| --- | --- | --- | --- |\n");
  std::vector<const Series*> times, memories;
  for (const Series& s : series) {
    (s.memory ? memories : times).push_back(&s);
    std::string ns, vs;
    for (const auto& [n, v] : s.points) {
      csv << s.name << ',' << n << ',' << v << ',' << s.unit << '\n';
      char b1[32], b2[32];
      std::snprintf(b1, sizeof b1, "%.0f", n);
      std::snprintf(b2, sizeof b2, s.memory ? "%.1f" : "%.3g", v);
      ns += (ns.empty() ? "" : " / ") + std::string(b1);
      vs += (vs.empty() ? "" : " / ") + std::string(b2);
    }
    std::printf("| %s [%s] | %s (%s) | %s | %.2f |\n", s.name.c_str(), s.unit.c_str(), ns.c_str(), s.n_unit.c_str(), vs.c_str(),
                Exponent(s));
  }
  if (auto st = Plot(out + "/growth_time", times, "log10 time [s]"); !st.ok()) {
    std::fprintf(stderr, "%s\n", st.message().c_str());
    return 1;
  }
  if (auto st = Plot(out + "/growth_memory", memories, "log10 memory [MB]"); !st.ok()) {
    std::fprintf(stderr, "%s\n", st.message().c_str());
    return 1;
  }
  std::fprintf(stderr, "wrote %s/growth.csv, growth_time.png, growth_memory.png\n", out.c_str());
  return 0;
}
