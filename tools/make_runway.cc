// Generates the bundled demo runway (data/runway/craters.json and scenario.json) from a seed.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>

#include "cairn/sim/runway.h"
#include "runway_files.h"

int main(int argc, char** argv) {
  CLI::App app{"make_runway: generate a seeded bomb-damaged runway for the Cairn demo"};
  app.option_defaults()->always_capture_default();  // --help shows every default
  cairn::sim::RunwaySpec spec;
  std::string out_dir = cairn::app::DefaultRunwayDir();
  app.add_option("--seed", spec.seed, "random seed");
  app.add_option("--craters", spec.craters, "number of craters");
  app.add_option("--out", out_dir, "output directory");
  CLI11_PARSE(app, argc, argv);
  std::filesystem::create_directories(out_dir);
  const auto data = cairn::sim::GenerateRunway(spec);
  if (auto st = cairn::app::SaveRunway(data, out_dir); !st.ok()) {
    std::fprintf(stderr, "make_runway: %s\n", st.message().c_str());
    return 1;
  }
  std::printf("wrote %zu craters and %zu obstacles to %s\n", data.craters.size(),
              data.obstacles.size(), out_dir.c_str());
  return 0;
}
