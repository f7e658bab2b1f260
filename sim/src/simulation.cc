#include "cairn/sim/simulation.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>

namespace cairn::sim {

using geometry::Ring;
using geometry::Vec2;

perception::Disc ObstacleAt(const MovingObstacle& o, double t) {
  return {o.disc.center + t * o.velocity, o.disc.radius};
}

namespace {

struct Echo {
  Ring region;
  double time;
};

// Does the remaining path, up to `horizon` metres along it, pass within `clearance` of an echo
// region?
bool PathBlocked(Vec2 from, const std::vector<Vec2>& remaining, const std::vector<Echo>& echoes,
                 double clearance, double horizon = std::numeric_limits<double>::infinity()) {
  Vec2 a = from;
  double along = 0;
  for (Vec2 b : remaining) {
    const double length = geometry::Distance(a, b);
    if (along + length > horizon) b = a + ((horizon - along) / length) * (b - a);
    for (const Echo& e : echoes)
      if (geometry::SegmentDistanceToPolygon(e.region, a, b) < clearance) return true;
    along += length;
    if (along >= horizon) break;
    a = b;
  }
  return false;
}

double TurningRadius(const planning::VehicleParams& v) { return v.wheelbase / std::tan(v.max_steer); }

// A thin wall across the vehicle's track just behind it (clear of it once grown by r), 3 turning
// radii to each side: a replanned path that would start backwards, which a car-like vehicle can
// only follow by a loop, must go around it, so a forward path wins whenever there is one.
Ring RearWall(const planning::VehicleState& state, double r, double turning_radius) {
  const Vec2 h{std::cos(state.yaw_WV), std::sin(state.yaw_WV)};
  const Vec2 n{-h.y, h.x};
  const Vec2 c = state.p_WV - (r + 0.4) * h;
  const double half = 3 * turning_radius + r, t = 0.1;
  return {c - half * n - t * h, c + half * n - t * h, c + half * n + t * h, c - half * n + t * h};
}

}  // namespace

SimulationResult RunSimulation(const SimulationScenario& sc) {
  SimulationResult result;
  const double plan_radius = sc.vehicle.radius + sc.tracking_margin;
  planning::PathQuery query{sc.start, sc.goal, plan_radius, 0.02};
  planning::PathResult plan;
  if (sc.initial_plan.size() >= 2) {
    plan.status = QueryStatus::kOk;
    plan.path = sc.initial_plan;
  } else {
    plan = planning::PlanPath(query, sc.craters);
  }
  if (plan.status != QueryStatus::kOk) {
    result.message = "initial plan failed: " + std::string(ToString(plan.status)) +
                     ": " + plan.message;
    return result;
  }
  result.plans.push_back(plan.path);
  planning::CarrotFollower follower(sc.vehicle, sc.carrot);
  follower.SetPath(plan.path);

  planning::VehicleState state{sc.start, sc.start_yaw, 0.0};
  std::vector<Echo> echoes;
  std::vector<double> ranges(sc.sonar.count, sc.sonar.max_range);
  double next_firing = 0.0;
  double front_range = std::numeric_limits<double>::infinity();  // nearest echo ahead
  bool hold = false;
  double travelled = 0, travelled_at_replan = -std::numeric_limits<double>::infinity();
  const double period = 1.0 / sc.sonar.rate_hz;

  for (double t = 0.0; t <= sc.max_time; t += sc.dt) {
    std::string event;
    if (t + 1e-9 >= next_firing) {
      next_firing += period;
      std::vector<perception::Disc> discs;
      for (const auto& o : sc.obstacles) discs.push_back(ObstacleAt(o, t));
      const auto readings = perception::SimulateRing(state.p_WV, state.yaw_WV, sc.sonar, discs);
      front_range = std::numeric_limits<double>::infinity();
      echoes.erase(std::remove_if(echoes.begin(), echoes.end(),
                                  [&](const Echo& e) { return t - e.time > sc.echo_memory; }),
                   echoes.end());
      for (size_t i = 0; i < readings.size(); ++i) {
        ranges[i] = readings[i].range;
        if (readings[i].range >= sc.sonar.max_range) continue;
        auto reading = readings[i];
        reading.range = std::max(reading.range, 0.05);
        echoes.push_back({perception::EchoRegion(reading, sc.sonar, sc.echo_thickness), t});
        const double off = std::remainder(reading.bearing_W - state.yaw_WV, 2 * M_PI);
        if (std::abs(off) <= M_PI / 4 + 1e-9) front_range = std::min(front_range, reading.range);
      }
      bool blocked = PathBlocked(state.p_WV, follower.RemainingPath(), echoes, plan_radius - 1e-6);
      if (blocked && travelled - travelled_at_replan < sc.commit_distance)
        blocked = PathBlocked(state.p_WV, follower.RemainingPath(), echoes, plan_radius - 1e-6,
                              sc.imminent_distance);
      if (blocked || hold) {
        std::vector<Ring> obstacles = sc.craters;
        for (const Echo& e : echoes) obstacles.push_back(e.region);
        planning::PathResult replan;
        // Forward first: with a wall behind the vehicle, at full clearance, then with only the
        // vehicle radius (a tight squeeze); only then without the wall (a path that starts
        // behind the vehicle, which a car-like vehicle follows by looping); else wait.
        const double squeeze = sc.vehicle.radius + 0.1;
        const std::pair<double, bool> attempts[] = {
            {plan_radius, true}, {squeeze, true}, {plan_radius, false}, {squeeze, false}};
        for (const auto& [r, walled] : attempts) {
          std::vector<Ring> with_wall = obstacles;
          if (walled) with_wall.push_back(RearWall(state, r, TurningRadius(sc.vehicle)));
          replan = planning::PlanPath({state.p_WV, sc.goal, r, 0.02}, walled ? with_wall : obstacles);
          if (replan.status == QueryStatus::kOk) break;
        }
        if (replan.status == QueryStatus::kOk) {
          follower.SetPath(replan.path);
          result.plans.push_back(replan.path);
          ++result.replans;
          travelled_at_replan = travelled;
          hold = false;
          event = "replan";
        } else {
          hold = true;
          event = std::string("hold:") + std::string(ToString(replan.status));
        }
      }
    }

    const planning::FollowerCommand cmd = follower.Update(state, sc.dt);
    if (cmd.done) {
      result.reached_goal = true;
      result.time = t;
      result.message = "goal reached";
      break;
    }
    double target = cmd.target_speed;
    // Braking-distance limit on what the front sonars see.
    const double free = std::max(0.0, front_range - 1.0);
    target = std::min(target, std::sqrt(2.0 * 0.5 * sc.vehicle.max_brake * free));
    if (hold) target = 0.0;
    const Vec2 before = state.p_WV;
    state = planning::StepVehicle(state, cmd.steer, target, sc.vehicle, sc.dt);
    travelled += geometry::Distance(before, state.p_WV);

    for (const Ring& crater : sc.craters)
      result.min_crater_clearance =
          std::min(result.min_crater_clearance,
                   geometry::DistanceToPolygon(crater, state.p_WV) - sc.vehicle.radius);
    for (const auto& o : sc.obstacles) {
      const auto d = ObstacleAt(o, t + sc.dt);
      result.min_obstacle_clearance =
          std::min(result.min_obstacle_clearance,
                   geometry::Distance(state.p_WV, d.center) - d.radius - sc.vehicle.radius);
    }
    result.trace.push_back({t + sc.dt, state.p_WV.x, state.p_WV.y, state.yaw_WV, state.speed,
                            cmd.steer, cmd.carrot.x, cmd.carrot.y, ranges, event});
  }
  if (!result.reached_goal) {
    result.time = sc.max_time;
    result.message = "goal not reached within " + std::to_string(sc.max_time) + " s";
  }
  return result;
}

Status WriteTraceCsv(const SimulationResult& result, const std::string& path) {
  std::ofstream out(path);
  if (!out) {
    return Error{"cannot write " + path};
  }
  out << "t,x,y,yaw,speed,steer,carrot_x,carrot_y";
  const size_t n = result.trace.empty() ? 0 : result.trace.front().ranges.size();
  for (size_t i = 0; i < n; ++i) out << ",sonar" << i;
  out << ",event\n" << std::setprecision(9);
  for (const auto& r : result.trace) {
    out << r.t << ',' << r.x << ',' << r.y << ',' << r.yaw << ',' << r.speed << ',' << r.steer
        << ',' << r.carrot_x << ',' << r.carrot_y;
    for (double v : r.ranges) out << ',' << v;
    out << ',' << r.event << '\n';
  }
  if (!out) return Error{"cannot write " + path};
  return Status();
}

}  // namespace cairn::sim
