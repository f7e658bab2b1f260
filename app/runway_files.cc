#include "runway_files.h"

#include <fstream>
#include <nlohmann/json.hpp>

#include "cairn/services/json_codec.h"

namespace cairn::app {
namespace {

using geometry::Vec2;
using nlohmann::json;
using services::CratersToJson;
using services::ReadFile;
using sim::RunwayData;

json PointJson(Vec2 p) { return json::array({p.x, p.y}); }
Vec2 JsonPoint(const json& j) { return {j.at(0).get<double>(), j.at(1).get<double>()}; }

}  // namespace

Status SaveRunway(const RunwayData& data, const std::string& dir) {
  {
    std::ofstream out(dir + "/craters.json");
    json j = json::parse(CratersToJson(data.craters));
    j["units"] = "m";
    j["generator"] = "tools/make_runway --seed " + std::to_string(data.spec.seed);
    out << j.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    if (!out) {
      return Error{"cannot write " + dir + "/craters.json"};
    }
  }
  json s;
  s["seed"] = data.spec.seed;
  s["runway"] = {{"length", data.spec.length}, {"width", data.spec.width}};
  s["routes"] = json::array();
  for (const auto& r : data.routes)
    s["routes"].push_back({{"name", r.name}, {"start", PointJson(r.start)}, {"goal", PointJson(r.goal)}});
  s["obstacles"] = json::array();
  for (const auto& o : data.obstacles)
    s["obstacles"].push_back({{"center", PointJson(o.disc.center)},
                              {"radius", o.disc.radius},
                              {"velocity", PointJson(o.velocity)}});
  s["vehicle"] = {{"radius", data.vehicle.radius},
                  {"wheelbase", data.vehicle.wheelbase},
                  {"max_speed", data.vehicle.max_speed}};
  std::ofstream out(dir + "/scenario.json");
  out << s.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  if (!out) {
    return Error{"cannot write " + dir + "/scenario.json"};
  }
  return Status();
}

Result<RunwayData> LoadRunway(const std::string& dir) {
  RunwayData data;
  auto craters = services::ReadCraterFile(dir + "/craters.json");
  if (!craters) return craters.error();
  data.craters = std::move(*craters);
  auto scenario = ReadFile(dir + "/scenario.json");
  if (!scenario) return scenario.error();
  try {
    const json s = json::parse(*scenario);
    data.spec.seed = s.at("seed").get<uint32_t>();
    data.spec.length = s.at("runway").at("length").get<double>();
    data.spec.width = s.at("runway").at("width").get<double>();
    for (const auto& r : s.at("routes"))
      data.routes.push_back({r.at("name").get<std::string>(), JsonPoint(r.at("start")),
                             JsonPoint(r.at("goal"))});
    for (const auto& o : s.at("obstacles"))
      data.obstacles.push_back({{JsonPoint(o.at("center")), o.at("radius").get<double>()},
                                JsonPoint(o.at("velocity"))});
    data.vehicle.radius = s.at("vehicle").at("radius").get<double>();
    data.vehicle.wheelbase = s.at("vehicle").at("wheelbase").get<double>();
    data.vehicle.max_speed = s.at("vehicle").at("max_speed").get<double>();
  } catch (const json::exception& e) {
    return Error{dir + "/scenario.json: " + e.what()};
  }
  if (data.routes.size() < 2) {
    return Error{dir + "/scenario.json: needs two routes"};
  }
  return data;
}



}  // namespace cairn::app
