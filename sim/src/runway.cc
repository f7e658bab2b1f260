#include "cairn/sim/runway.h"

#include <cmath>
#include <cstdlib>
#include <random>


namespace cairn::sim {

using geometry::Ring;
using geometry::Vec2;

namespace {

// A star-shaped polygon around c: sorted angles make it simple by construction; deep radial
// notches make some of them concave.
Ring RandomCrater(std::mt19937& rng, Vec2 c, double radius, bool concave) {
  std::uniform_int_distribution<int> count(8, 14);
  std::uniform_real_distribution<double> jitter(0.85, 1.0);
  std::uniform_real_distribution<double> phase(0.0, 2 * M_PI);
  const int n = count(rng);
  const double a0 = phase(rng);
  Ring ring;
  for (int k = 0; k < n; ++k) {
    const double a = a0 + 2 * M_PI * k / n;
    double r = radius * jitter(rng);
    if (concave && k % 4 == 1) r *= 0.45;  // notch
    ring.push_back(c + r * Vec2{std::cos(a), std::sin(a)});
  }
  return ring;
}

}  // namespace

RunwayData GenerateRunway(const RunwaySpec& spec) {
  RunwayData data;
  data.spec = spec;
  data.routes = {{"paper", {0.0, 0.0}, {100 * kFoot, 100 * kFoot}},
                 {"end_to_end", {-5.0, spec.width * 0.4}, {spec.length - 5.0, spec.width * 0.4}}};
  const double plan_radius = data.vehicle.radius + SimulationScenario{}.tracking_margin;
  std::mt19937 rng(spec.seed);
  std::uniform_real_distribution<double> ux(5.0, spec.length - 15.0), uy(-5.0, spec.width - 5.0);
  std::uniform_real_distribution<double> ur(0.15 * spec.max_crater_diameter,
                                            0.5 * spec.max_crater_diameter);
  std::uniform_real_distribution<double> angle(0.0, 2 * M_PI);
  for (int attempt = 0; attempt < 10000 && static_cast<int>(data.craters.size()) < spec.craters;
       ++attempt) {
    const double r = ur(rng);
    Vec2 c{ux(rng), uy(rng)};
    const int index = static_cast<int>(data.craters.size());
    // Every fourth crater overlaps the previous one.
    if (index % 4 == 3) {
      const Vec2 prev = data.craters.back()[0];
      const double a = angle(rng);
      c = prev + 0.6 * r * Vec2{std::cos(a), std::sin(a)};
    }
    bool near_route_end = false;
    for (const Route& route : data.routes)
      for (Vec2 p : {route.start, route.goal})
        if (geometry::Distance(p, c) < r + plan_radius + 2.0) near_route_end = true;
    if (near_route_end) continue;
    Ring crater = RandomCrater(rng, c, r, index % 2 == 1);
    std::vector<Ring> candidate = data.craters;
    candidate.push_back(crater);
    bool plannable = true;
    for (const Route& route : data.routes) {
      const auto result = planning::PlanPath({route.start, route.goal, plan_radius, 0.02}, candidate);
      plannable = plannable && result.status == QueryStatus::kOk;
    }
    if (plannable) data.craters = std::move(candidate);
  }
  // Unexpected obstacles on the end-to-end drive: one stationary on the plan, one walking across.
  const Route& drive = data.routes[1];
  const auto plan =
      planning::PlanPath({drive.start, drive.goal, plan_radius, 0.02}, data.craters);
  if (plan.status == QueryStatus::kOk && plan.path.size() >= 2) {
    auto point_at = [&](double fraction, Vec2* tangent) {
      double target = fraction * plan.length, run = 0.0;
      for (size_t i = 1; i < plan.path.size(); ++i) {
        const double seg = geometry::Distance(plan.path[i - 1], plan.path[i]);
        if (run + seg >= target) {
          *tangent = (1.0 / seg) * (plan.path[i] - plan.path[i - 1]);
          return plan.path[i - 1] + ((target - run) / seg) * (plan.path[i] - plan.path[i - 1]);
        }
        run += seg;
      }
      *tangent = {1, 0};
      return plan.path.back();
    };
    Vec2 tangent;
    const Vec2 still = point_at(0.35, &tangent);
    data.obstacles.push_back({{still, 0.6}, {0.0, 0.0}});
    const Vec2 crossing = point_at(0.75, &tangent);
    const Vec2 normal{-tangent.y, tangent.x};
    const double speed = 0.5, arrival = 0.75 * plan.length / 1.6;
    data.obstacles.push_back({{crossing - (speed * arrival) * normal, 0.5}, speed * normal});
  }
  return data;
}

}  // namespace cairn::sim
