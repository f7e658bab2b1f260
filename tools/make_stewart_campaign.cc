// Writes a stewart_calibrate request with a simulated 2C/2 measurement campaign (seeded):
// injected joint and offset errors, optional theodolite noise. The true parameters go to a side
// file so results can be checked.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cairn/geometry/stewart_calibration.h"

int main(int argc, char** argv) {
  using namespace cairn::geometry;
  CLI::App app{"make_stewart_campaign: simulated calibration measurements (2C/2)"};
  app.option_defaults()->always_capture_default();  // --help shows every default
  CampaignOptions o;
  std::string out = "campaign.json", method = "leg_residual";
  app.add_option("--poses", o.poses, "number of measured poses");
  app.add_option("--seed", o.seed, "random seed");
  app.add_flag("--noise", o.noise, "add the theodolite noise (0.0024 in, 0.0285 deg)");
  app.add_option("--method", method, "leg_residual or perturbation");
  app.add_option("--out", out, "request file to write");
  CLI11_PARSE(app, argc, argv);
  const StewartPlatform nominal = CalibrationStudyPlatform();
  const Campaign c = SimulateCampaign(nominal, o);
  nlohmann::json j;
  j["type"] = "stewart_calibrate";
  j["id"] = "campaign-" + std::to_string(o.poses) + "-seed-" + std::to_string(o.seed);
  j["platform"] = "calibration_study";
  j["method"] = method;
  j["measurements"] = nlohmann::json::array();
  for (const auto& m : c.measurements) {
    j["measurements"].push_back(
        {{"pose", {{"position", {m.pose.p_BP.x(), m.pose.p_BP.y(), m.pose.p_BP.z()}},
                   {"rpy", {m.pose.rpy.x(), m.pose.rpy.y(), m.pose.rpy.z()}}}},
         {"leg_lengths", std::vector<double>(m.readings.data(), m.readings.data() + 6)}});
  }
  nlohmann::json truth;
  for (int i = 0; i < 6; ++i) {
    truth["base"].push_back({c.truth.b[i].x(), c.truth.b[i].y(), c.truth.b[i].z()});
    truth["plate"].push_back({c.truth.p[i].x(), c.truth.p[i].y(), c.truth.p[i].z()});
    truth["offsets"].push_back(c.truth.offset[i]);
  }
  std::ofstream(out) << j.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  std::ofstream(out + ".truth.json") << truth.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  std::printf("wrote %s (%d poses) and %s.truth.json\n", out.c_str(), o.poses, out.c_str());
  return 0;
}
