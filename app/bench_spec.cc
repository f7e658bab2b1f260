#include "bench_spec.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "cairn/planning/path_planner.h"
#include "cairn/planning/path_planners.h"
#include "cairn/services/arm_messages.h"
#include "cairn/services/data_paths.h"
#include "cairn/services/json_codec.h"
#include "cairn/services/json_keys.h"
#include "cairn/sim/crater_field.h"

namespace cairn::app {
namespace {

using geometry::Vec2;
using nlohmann::json;

Vec2 Point(const json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number())
    throw std::runtime_error(what + " must be [x, y]");
  return {j[0].get<double>(), j[1].get<double>()};
}

// One problem of the spec: inline craters, a craters file ("runway": FILE relative to the spec,
// or "bundled"), or a seeded random field at constant density (10 m per sqrt(obstacle)).
Problem ParseProblem(const json& j, const std::filesystem::path& spec_dir) {
  Problem p;
  if (!j.is_object() || !j.contains("name") || !j["name"].is_string()) throw std::runtime_error("a problem needs a \"name\"");
  p.name = j["name"].get<std::string>();
  if (p.name.empty() || p.name.find_first_of("/\\ ") != std::string::npos)
    throw std::runtime_error("problem name \"" + p.name + "\" must be a plain file name");
  if (j.value("kind", std::string()) == "arm") {
    json request = j;
    request.erase("name");
    request.erase("kind");
    request["type"] = "arm_plan";
    request["id"] = p.name;
    if (request.contains("map") && request["map"].is_string())
      request["map"] = (spec_dir / request["map"].get<std::string>()).string();
    if (auto st = services::ParseArmPlanRequest(request.dump(), &p.arm_request); !st.ok())
      throw std::runtime_error(p.name + ": " + st.message());
    p.arm = true;
    return p;
  }
  if (Status keys = services::CheckJsonKeys(j, {"name", "kind", "robot_radius", "craters", "runway", "random", "start",
                                                "goal", "state_space", "turning_radius", "start_yaw", "goal_yaw"},
                                            p.name);
      !keys.ok())
    throw std::runtime_error(keys.message());
  p.robot_radius = j.value("robot_radius", p.robot_radius);
  // The path query's own range (path_messages.h): a radius of 1e200 crashed CGAL's Minkowski sum.
  if (!(p.robot_radius > 0 && p.robot_radius <= 1e4))
    throw std::runtime_error(p.name + ": robot_radius must be in (0, 1e4] m, got " + geometry::FullPrecision(p.robot_radius));
  if (j.contains("craters")) {
    if (auto st = services::ParseCraters(json{{"craters", j["craters"]}}.dump(), &p.craters); !st.ok())
      throw std::runtime_error(p.name + ": " + st.message());
  } else if (j.contains("runway")) {
    const std::string given = j["runway"].get<std::string>();
    const std::string file = given == "bundled" ? services::DefaultRunwayDir() + "/craters.json"
                                                : (spec_dir / given).string();
    auto craters = services::ReadCraterFile(file);  // bounded, regular files only
    if (!craters) throw std::runtime_error(p.name + ": cannot read craters: " + craters.message());
    p.craters = std::move(*craters);
  } else if (j.contains("random")) {
    const json& r = j["random"];
    if (Status keys = services::CheckJsonKeys(r, {"obstacles", "vertices", "seed"}, p.name + ".random"); !keys.ok())
      throw std::runtime_error(keys.message());
    auto integer = [&](const char* key, long long fallback, long long lo, long long hi) {
      auto v = services::JsonInteger(r, key, fallback, lo, hi);
      if (!v) throw std::runtime_error(p.name + ".random: " + v.message());
      return *v;
    };
    const int count = static_cast<int>(integer("obstacles", 20, 1, 5000));
    const int vertices = static_cast<int>(integer("vertices", 8, 3, 200));
    const auto field_seed = static_cast<uint32_t>(integer("seed", 1, 0, 4294967295LL));
    if (count < 1 || count > 5000 || vertices < 3 || vertices > 200)
      throw std::runtime_error(p.name + ": random needs 1..5000 obstacles of 3..200 vertices");
    const double side = 10.0 * std::sqrt(static_cast<double>(count));
    p.craters = sim::RandomCraterField(field_seed, count, side, 1.5, 4.0, vertices, vertices);
    p.start = {-p.robot_radius - 1, -p.robot_radius - 1};
    p.goal = {side + p.robot_radius + 1, side + p.robot_radius + 1};
  } else {
    throw std::runtime_error(p.name + ": give \"craters\", \"runway\" or \"random\"");
  }
  if (j.contains("start")) p.start = Point(j["start"], p.name + ".start");
  if (j.contains("goal")) p.goal = Point(j["goal"], p.name + ".goal");
  p.space.kind = j.value("state_space", std::string("R2"));
  p.space.turning_radius = j.value("turning_radius", 0.0);
  p.space.start_yaw = j.value("start_yaw", 0.0);
  p.space.goal_yaw = j.value("goal_yaw", 0.0);
  if (const std::string bad = planning::CheckStateSpace(p.space); !bad.empty()) throw std::runtime_error(p.name + ": " + bad);
  if (Status bad = planning::ValidateCraters(p.craters, {}); !bad.ok()) throw std::runtime_error(p.name + ": " + bad.message());
  return p;
}


void CheckCount(const json& array, const char* what, size_t most) {
  if (!array.is_array()) throw std::runtime_error(std::string(what) + " must be an array");
  if (array.size() > most)
    throw std::runtime_error("at most " + std::to_string(most) + " " + what + ", got " + std::to_string(array.size()));
}

}  // namespace

Result<BenchSpec> ParseBenchSpec(const std::string& text, const std::filesystem::path& spec_dir) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return Error{"a bench spec is a JSON object"};
  CAIRN_RETURN_IF_ERROR(services::CheckJsonKeys(j, {"problems", "planners", "runs", "time_limit", "memory_limit_mb", "seed"}));
  BenchSpec spec;
  try {
    if (!j.contains("problems") || !j.contains("planners")) return Error{"needs problems and planners"};
    CheckCount(j["problems"], "problems", kMaxBenchProblems);
    CheckCount(j["planners"], "planners", kMaxBenchPlanners);
    for (const auto& pj : j["problems"]) spec.problems.push_back(ParseProblem(pj, spec_dir));
    for (const auto& n : j["planners"]) {
      if (n.is_object()) {
        if (Status keys = services::CheckJsonKeys(n, {"service", "domain", "name"}, "planners[]"); !keys.ok())
          return keys.error();
        if (n.value("service", std::string()) != "cairn/path")
          return Error{"a service planner needs \"service\": \"cairn/path\""};
        ServicePlannerSpec sp;
        sp.name = n.value("name", sp.name);
        auto domain = services::JsonInteger(n, "domain", sp.domain, 0, 232);
        if (!domain) return Error{"planner \"" + sp.name + "\": " + domain.message()};
        sp.domain = static_cast<int>(*domain);
        if (sp.domain < 0 || sp.domain > 232) return Error{"planner \"" + sp.name + "\": domain must be in [0, 232]"};
        spec.service_planners.push_back(sp);
        spec.planners.push_back("service:" + std::to_string(spec.service_planners.size() - 1));
        continue;
      }
      const std::string name = n.get<std::string>();
      if (auto known = planning::PathPlanners().Get(name); !known) return known.error();
      spec.planners.push_back(name);
    }
    auto runs = services::JsonInteger(j, "runs", spec.runs, 1, 1000);
    if (!runs) return runs.error();
    spec.runs = static_cast<int>(*runs);
    spec.time_limit = j.value("time_limit", spec.time_limit);
    spec.memory_mb = j.value("memory_limit_mb", spec.memory_mb);
    // A string here used to end in an uncaught type_error (SIGABRT).
    auto seed = services::JsonInteger(j, "seed", spec.seed, 1, 4294967295LL);
    if (!seed) return seed.error();
    spec.seed = static_cast<unsigned>(*seed);
  } catch (const std::exception& e) {
    return Error{e.what()};
  }
  if (spec.problems.empty() || spec.planners.empty()) return Error{"needs problems and planners"};
  if (spec.runs < 1 || spec.runs > 1000) return Error{"runs must be in 1..1000"};
  if (!(spec.time_limit > 0 && spec.time_limit <= 600)) return Error{"time_limit must be in (0, 600] s"};
  if (!(spec.memory_mb > 0 && spec.memory_mb <= 1e6)) return Error{"memory_limit_mb must be in (0, 1e6]"};
  if (spec.seed == 0) return Error{"seed must be positive"};
  return spec;
}

}  // namespace cairn::app
