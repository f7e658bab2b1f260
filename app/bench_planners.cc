// `cairn bench-planners`: OMPL's own ompl::tools::Benchmark over Cairn's worlds, with the exact
// visibility graph (as geometric_VisibilityGraph) among the planners and every run measured
// against the true optimum. Output: one OMPL benchmark log per problem (the format
// ompl_benchmark_statistics reads), DIR/summary.csv, a picture per problem of each planner's best
// path, and a JSON summary on stdout.
#include "bench_planners.h"
#include "bench_spec.h"

#include <ompl/base/goals/GoalState.h>
#include <ompl/config.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cairn/common/quantile.h"
#include "cairn/planning/arm_motion_planner.h"
#include "cairn/planning/ompl_setup.h"
#include "cairn/planning/path_planner.h"
#include "cairn/planning/sampling_planner.h"
#include "cairn/render/box_plot.h"
#include "cairn/render/scene_render.h"
#include "cairn/services/arm_queries.h"
#include "cairn/services/data_paths.h"
#include "cairn/services/dds_client.h"
#include "cairn/services/json_codec.h"
#include "cairn/sim/crater_field.h"
#include "report.h"

namespace cairn::app {
namespace {

namespace ob = ompl::base;
namespace ot = ompl::tools;
using geometry::Ring;
using geometry::Vec2;
using nlohmann::json;

constexpr int kExitError = 1;


// Type-7 quantiles (cairn/common/quantile.h), stated in docs/queries.md's bench section.
double Percentile(std::vector<double> v, double p) { return Quantile(std::move(v), p); }

// Debian's OMPL 1.5.2 is built with an empty OMPL_VERSION, so Benchmark's log starts
// "OMPL version " and ompl_benchmark_statistics stores that text as experiments.version. The
// line is rewritten with the version the headers do carry (OMPL_{MAJOR,MINOR,PATCH}_VERSION).
Status FixOmplVersionLine(const std::string& log) {
  std::ifstream in(log, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string bare = "OMPL version \n";
  if (text.compare(0, bare.size(), bare) != 0) return Status();
  text.replace(0, bare.size(), "OMPL version " + std::to_string(OMPL_MAJOR_VERSION) + "." +
                                   std::to_string(OMPL_MINOR_VERSION) + "." + std::to_string(OMPL_PATCH_VERSION) + "\n");
  std::ofstream out(log, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) return Error{"cannot rewrite " + log};
  return Status();
}

// A planner under test that is any DDS participant answering cairn/path/request with
// cairn/path/reply (another cairnd, or a user's own planner built on proto/cairn.idl): the
// problem's craters and robot radius go in the request, the reply's path comes back into OMPL and
// is checked like every other planner's. Its time is the full round trip.
class DdsPathPlanner : public ob::Planner {
 public:
  DdsPathPlanner(const ob::SpaceInformationPtr& si, const std::string& name, services::DdsClient* client,
                 const Problem* problem)
      : ob::Planner(si, name), client_(client), problem_(problem) {}
  ob::PlannerStatus solve(const ob::PlannerTerminationCondition& ptc) override {
    checkValidity();
    const ob::State* start = pis_.nextStart();
    const auto* goal = dynamic_cast<const ob::GoalState*>(pdef_->getGoal().get());
    if (!start || !goal) return ob::PlannerStatus::INVALID_START;
    if (problem_->space.kind != "R2") return ob::PlannerStatus::ABORT;  // cairn/path plans points in R²
    services::PathRequestMsg request;
    request.query = {planning::R2State(start), planning::R2State(goal->getState()), problem_->robot_radius, 0.02};
    request.craters = problem_->craters;
    request.id = "bench-" + std::to_string(++calls_);
    // The termination condition has no deadline to read; the request's own limit is the spec's.
    (void)ptc;
    auto reply = client_->Call<services::PathQuery>(request, std::chrono::milliseconds(time_limit_ms_));
    if (!reply) return ob::PlannerStatus::TIMEOUT;
    if (reply->status == services::QueryStatus::kStartInCollision) return ob::PlannerStatus::INVALID_START;
    if (reply->status == services::QueryStatus::kGoalInCollision) return ob::PlannerStatus::INVALID_GOAL;
    if (reply->status == services::QueryStatus::kTimeout) return ob::PlannerStatus::TIMEOUT;
    if (reply->status != services::QueryStatus::kOk || reply->path.size() < 2) return ob::PlannerStatus::ABORT;
    pdef_->addSolutionPath(planning::PathThrough(si_, reply->path), false, 0.0, getName());
    return ob::PlannerStatus::EXACT_SOLUTION;
  }
  void set_time_limit(double seconds) { time_limit_ms_ = static_cast<int>(seconds * 1000); }

 private:
  services::DdsClient* client_;
  const Problem* problem_;
  int calls_ = 0, time_limit_ms_ = 1000;
};

struct ServicePlanner {
  std::string name;  // as logged: geometric_<name>
  int domain = 42;
  std::unique_ptr<services::DdsClient> client;
};

struct PlannerTally {
  int runs = 0, solved = 0;
  bool all_clear = true;
  std::vector<double> times, lengths, ratios;
  std::vector<Vec2> best;
  double best_length = INFINITY;
};

// A REAL run property as OMPL's log keeps it: full precision.
std::string Real(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

// OMPL's Benchmark with the spec's limits: no progress display, no console file in the working
// directory, lengths of the planners' own (unsimplified) paths.
void RunBenchmark(ot::Benchmark& bench, double time_limit, double memory_mb, int runs) {
  ot::Benchmark::Request request(time_limit, memory_mb, runs);
  request.displayProgress = false;
  request.saveConsoleOutput = false;
  request.simplify = false;
  bench.benchmark(request);
  std::fprintf(stderr, "\n");
}

// The spec's name of a planner instance (OMPL renames some after setup: kBITstar).
std::string PlannerNameOf(const ob::Planner* planner, const std::vector<ob::PlannerPtr>& instances,
                          const std::vector<std::string>& names) {
  for (size_t k = 0; k < instances.size() && k < names.size(); ++k)
    if (instances[k].get() == planner) return names[k];
  return "";
}

// Box plots of one problem's runs, one box per planner: time always, optimality ratio when the
// problem has an optimum (R²).
Status WriteBoxes(const std::string& out_dir, const std::string& problem, const std::vector<ob::PlannerPtr>& instances,
                  std::map<const ob::Planner*, PlannerTally>& tally, bool ratios) {
  std::vector<render::BoxSeries> time, ratio;
  for (const auto& instance : instances) {
    const PlannerTally& t = tally[instance.get()];
    std::vector<double> positive;
    for (double x : t.times) positive.push_back(std::max(x, 1e-7));  // log axis; OMPL rounds to 0 for the fastest
    time.push_back({instance->getName(), positive});
    ratio.push_back({instance->getName(), t.ratios});
  }
  CAIRN_RETURN_IF_ERROR(render::WriteBoxPlot(out_dir + "/" + problem + "_time", "bench-planners " + problem + ": time per run",
                                             "time [s]", time, true));
  if (!ratios) return Status();
  return render::WriteBoxPlot(out_dir + "/" + problem + "_ratio",
                              "bench-planners " + problem + ": length / optimal length", "optimality ratio", ratio, false);
}

// An arm problem: OMPL's Benchmark in the chain's joint space, validity and motions as arm_plan's
// (planning/arm_motion_planner.h). No exact optimum is known here, so runs carry their length and
// an independent dense re-check of the path's clearance (states 5 mm of arm motion apart, the
// world's distances) instead of a ratio. Planners that only plan points in the plane (the
// visibility graph, DDS path services) are skipped and listed as such.
int BenchArmProblem(const Problem& p, const std::vector<std::string>& planners, int runs, double time_limit, double memory_mb,
                    const std::string& out_dir, std::ofstream& csv, Report& report) {
  services::ArmPlanRequestMsg request = p.arm_request;
  auto world = services::ArmPlanWorld(&request, services::QueryContext{});
  json pj = {{"name", p.name}, {"kind", "arm"}};
  if (!world) {
    pj["error"] = world.message();
    report["problems"].push_back(pj);
    return 3;
  }
  const geometry::SerialChain& chain = request.chain.chain;
  // The problem's own checks (chain, sizes, limits, both ends clear) as arm_plan makes them.
  planning::ArmPlanOptions checks;
  checks.clearance = request.clearance;
  if (const auto refused = planning::CheckArmPlan(chain, *world, request.q_start, request.q_goal, checks)) {
    pj["error"] = refused->message;
    report["problems"].push_back(pj);
    return 3;
  }
  auto setup = planning::MakeArmSetup(chain, *world, request.q_start, request.q_goal, request.clearance);
  ot::Benchmark bench(*setup, p.name);
  std::vector<ob::PlannerPtr> instances;
  std::map<const ob::Planner*, PlannerTally> tally;
  for (const auto& n : planners) {
    auto planner = planning::MakeSamplingPlanner(n, setup->getSpaceInformation());
    if (!planner) {
      pj["skipped"].push_back(n.rfind("service:", 0) == 0 ? "a cairn/path service" : n);
      continue;
    }
    instances.push_back(planner);
    bench.addPlanner(planner);
  }
  int done = 0;
  const int total = runs * static_cast<int>(instances.size());
  const int dof = chain.dof();
  bench.setPostRunEvent([&](const ob::PlannerPtr& planner, ot::Benchmark::RunProperties& run) {
    PlannerTally& t = tally[planner.get()];
    ++t.runs;
    const auto pdef = planner->getProblemDefinition();
    if (pdef->hasExactSolution()) {
      const auto* solution = pdef->getSolutionPath()->as<ompl::geometric::PathGeometric>();
      double clearance = INFINITY;
      for (size_t i = 1; i < solution->getStateCount(); ++i) {
        const Eigen::VectorXd a = planning::JointState(solution->getState(i - 1), dof);
        const Eigen::VectorXd b = planning::JointState(solution->getState(i), dof);
        const int k = std::max(1, static_cast<int>(std::ceil(planning::SweepBound(chain, a, b) / 0.005)));
        for (int s = 0; s <= k; ++s)
          clearance = std::min(clearance, world->MinClearance(chain, geometry::FramePoses(chain, a + (b - a) * (double(s) / k))));
      }
      const bool clear = clearance >= request.clearance - 1e-9;
      ++t.solved;
      t.all_clear = t.all_clear && clear;
      t.lengths.push_back(solution->length());
      run["min clearance REAL"] = Real(clearance);
      run["clear BOOLEAN"] = clear ? "1" : "0";
    }
    if (run.count("time REAL")) t.times.push_back(std::stod(run.at("time REAL")));
    std::fprintf(stderr, "\rbench-planners %s: %d/%d runs", p.name.c_str(), ++done, total);
  });
  RunBenchmark(bench, time_limit, memory_mb, runs);
  const std::string log = out_dir + "/" + p.name + ".log";
  if (!bench.saveResultsToFile(log.c_str())) return ReportFailure("cannot write " + log, kExitError);
  if (Status fixed = FixOmplVersionLine(log); !fixed.ok()) return ReportFailure(fixed.message(), kExitError);
  pj["log"] = log;
  pj["joints"] = dof;
  int exit_code = 0;
  for (const auto& instance : instances) {
    const PlannerTally& t = tally[instance.get()];
    pj["planners"].push_back({{"planner", instance->getName()},
                              {"runs", t.runs},
                              {"solved", t.solved},
                              {"time_p50", Percentile(t.times, 0.5)},
                              {"time_p90", Percentile(t.times, 0.9)},
                              {"length_p50", Percentile(t.lengths, 0.5)},
                              {"all_clear", t.all_clear}});
    csv << instance->getName() << ',' << p.name << ',' << t.runs << ',' << (t.runs ? 100.0 * t.solved / t.runs : 0) << ','
        << Percentile(t.times, 0.5) << ',' << Percentile(t.times, 0.9) << ',' << Percentile(t.lengths, 0.5) << ",,,"
        << (t.all_clear ? 1 : 0) << '\n';
    if (!t.all_clear) exit_code = 3;
  }
  if (auto st = WriteBoxes(out_dir, p.name, instances, tally, false); !st.ok()) return ReportFailure(st.message(), kExitError);
  report["problems"].push_back(pj);
  report.Say("%s: arm of %d joints -> %s (+ _time.png)\n", p.name.c_str(), dof, log.c_str());
  return exit_code;
}

}  // namespace

int RunBenchPlanners(const BenchPlannersArgs& args) {
  std::string error;
  const auto text = services::ReadFile(args.spec);
  if (!text) return ReportFailure(text.message(), kExitError);
  auto parsed = ParseBenchSpec(*text, std::filesystem::path(args.spec).parent_path());
  if (!parsed) return ReportFailure(args.spec + ": " + parsed.message(), kExitError);
  BenchSpec& spec = *parsed;
  std::vector<Problem>& problems = spec.problems;
  std::vector<std::string>& planners = spec.planners;  // names; "service:K" for service_planners[K]
  std::vector<ServicePlanner> service_planners;
  for (const auto& sp : spec.service_planners) service_planners.push_back({sp.name, sp.domain, nullptr});
  const int runs = spec.runs;
  const double time_limit = spec.time_limit, memory_mb = spec.memory_mb;
  const unsigned seed = spec.seed;
  for (auto& sp : service_planners) {
    services::DdsConfig config;
    config.domain_id = sp.domain;
    config.participant_name = "cairn-bench-planners";
    auto created = services::DdsClient::Create(config);
    const std::string error = created ? "" : created.message();
    if (created) sp.client = std::move(*created);
    if (!sp.client || !sp.client->WaitForServer(std::chrono::seconds(15)).ok())
      return ReportFailure("planner \"" + sp.name + "\": no server answers cairn/path on DDS domain " +
                               std::to_string(sp.domain) + (error.empty() ? "" : ": " + error),
                           kExitError);
  }
  std::error_code ec;
  std::filesystem::create_directories(args.out_dir, ec);
  if (ec) return ReportFailure("cannot create " + args.out_dir + ": " + ec.message(), kExitError);

  ompl::msg::noOutputHandler();
  ompl::RNG::setSeed(seed);
  JsonOutput() = true;  // the summary is JSON (like build-map's report); progress goes to stderr
  Report report;
  report["out_dir"] = args.out_dir;
  std::ofstream csv(args.out_dir + "/summary.csv");
  csv << "planner,problem,runs,solved_percent,time_p50,time_p90,length_p50,ratio_p50,ratio_p90,all_clear\n";
  csv.precision(10);
  int exit_code = 0;
  for (const Problem& p : problems) {
    if (p.arm) {
      const int code = BenchArmProblem(p, planners, runs, time_limit, memory_mb, args.out_dir, csv, report);
      if (code == kExitError) return code;
      exit_code = std::max(exit_code, code);
      continue;
    }
    // Curved motions are checked as polylines within kCurveChordTolerance of the curve: obstacles
    // grown by 2 tolerances more keep the curve (and the dense polyline checked below) at the full
    // radius. The R² optimum among the same obstacles is a lower bound for a curved path.
    const bool curved = p.space.kind != "R2";
    const auto t0 = std::chrono::steady_clock::now();
    const planning::PreparedWorld world(
        p.craters, {p.robot_radius + (curved ? 2 * planning::kCurveChordTolerance : 0.0), 0.02});
    const double prepare_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const planning::ObstacleMap& map = world.graph().map();
    const planning::PathResult exact = world.Query(p.start, p.goal);
    // cairnd's case: the graph prepared once per crater set (off the query path), then queries.
    std::vector<double> query_s;
    for (int k = 0; k < 21; ++k) {
      const auto q0 = std::chrono::steady_clock::now();
      static_cast<void>(world.Query(p.start, p.goal));
      query_s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - q0).count());
    }
    json pj = {{"name", p.name}, {"craters", p.craters.size()}, {"obstacle_vertices", map.num_vertices()},
               {"state_space", p.space.kind}};
    if (exact.status != QueryStatus::kOk) {
      pj["error"] = "no exact path: " + exact.message;
      report["problems"].push_back(pj);
      exit_code = 3;
      continue;
    }
    if (const std::string bad = planning::CheckTurningRadiusForExtent(p.space, map, p.start, p.goal); !bad.empty())
      return ReportFailure(p.name + ": " + bad, kExitError);
    pj["optimal_length"] = exact.length;
    pj["prepare_s"] = prepare_s;  // growth + visibility graph
    pj["prepared_query_s"] = Percentile(query_s, 0.5);
    auto setup = planning::MakeSetup(map, p.start, p.goal, p.space);
    ot::Benchmark bench(*setup, p.name);
    // Tallies by planner object (OMPL names some planners differently after setup: kBITstar).
    std::vector<ob::PlannerPtr> instances;
    std::map<const ob::Planner*, PlannerTally> tally;
    for (const auto& n : planners) {
      if (n.rfind("service:", 0) == 0) {
        ServicePlanner& sp = service_planners[std::stoul(n.substr(8))];
        auto planner = std::make_shared<DdsPathPlanner>(setup->getSpaceInformation(), sp.name, sp.client.get(), &p);
        planner->set_time_limit(time_limit);
        instances.push_back(planner);
      } else {
        instances.push_back(planning::MakePlanner(n, setup->getSpaceInformation(), map));
      }
      bench.addPlanner(instances.back());
    }
    int done = 0;
    const int total = runs * static_cast<int>(planners.size());
    // Cairn's run properties: the optimum, the run's exact length and ratio, and an independent
    // clearance check against the original craters (not the validator's grown polygons).
    // Roadmap planners walk edges both ways: their Dubins motions must be clear both ways.
    bench.setPreRunEvent([&](const ob::PlannerPtr& planner) {
      planning::CheckMotionsBothWays(setup->getSpaceInformation(),
                                     planning::WalksEdgesBothWays(PlannerNameOf(planner.get(), instances, planners)));
    });
    bench.setPostRunEvent([&](const ob::PlannerPtr& planner, ot::Benchmark::RunProperties& run) {
      PlannerTally& t = tally[planner.get()];
      ++t.runs;
      run["optimal length REAL"] = std::to_string(exact.length);
      std::vector<Vec2> path;
      const auto pdef = planner->getProblemDefinition();
      double length = 0;
      if (pdef->hasExactSolution()) {
        const auto* solution = pdef->getSolutionPath()->as<ompl::geometric::PathGeometric>();
        path = planning::DensePath(*solution, p.space);
        length = solution->length();  // the curve's length in a curved space
      }
      bool clear = !path.empty();
      for (size_t i = 1; i < path.size(); ++i)
        for (const Ring& c : p.craters)
          clear = clear && geometry::SegmentDistanceToPolygon(c, path[i - 1], path[i]) >= p.robot_radius - 1e-6;
      if (!path.empty()) {
        ++t.solved;
        t.all_clear = t.all_clear && clear;
        t.lengths.push_back(length);
        t.ratios.push_back(length / exact.length);
        if (length < t.best_length) t.best_length = length, t.best = path;
        run["exact solution length REAL"] = Real(length);
        run["optimality ratio REAL"] = Real(length / exact.length);
        run["clear BOOLEAN"] = clear ? "1" : "0";
      }
      if (run.count("time REAL")) t.times.push_back(std::stod(run.at("time REAL")));
      std::fprintf(stderr, "\rbench-planners %s: %d/%d runs", p.name.c_str(), ++done, total);
    });
    RunBenchmark(bench, time_limit, memory_mb, runs);
    const std::string log = args.out_dir + "/" + p.name + ".log";
    if (!bench.saveResultsToFile(log.c_str())) return ReportFailure("cannot write " + log, kExitError);
    if (Status fixed = FixOmplVersionLine(log); !fixed.ok()) return ReportFailure(fixed.message(), kExitError);
  if (Status fixed = FixOmplVersionLine(log); !fixed.ok()) return ReportFailure(fixed.message(), kExitError);
    pj["log"] = log;
    render::Scene scene;
    scene.craters = p.craters;
    scene.grown = map.regions();
    scene.grown_by = p.robot_radius;
    for (const auto& instance : instances) {
      const std::string name = instance->getName();
      PlannerTally& t = tally[instance.get()];
      json tj = {{"planner", name},
                 {"runs", t.runs},
                 {"solved", t.solved},
                 {"time_p50", Percentile(t.times, 0.5)},
                 {"time_p90", Percentile(t.times, 0.9)},
                 {"length_p50", Percentile(t.lengths, 0.5)},
                 {"ratio_p50", Percentile(t.ratios, 0.5)},
                 {"ratio_p90", Percentile(t.ratios, 0.9)},
                 {"all_clear", t.all_clear}};
      pj["planners"].push_back(tj);
      csv << name << ',' << p.name << ',' << t.runs << ',' << (t.runs ? 100.0 * t.solved / t.runs : 0) << ','
          << Percentile(t.times, 0.5) << ',' << Percentile(t.times, 0.9) << ',' << Percentile(t.lengths, 0.5) << ','
          << Percentile(t.ratios, 0.5) << ',' << Percentile(t.ratios, 0.9) << ',' << (t.all_clear ? 1 : 0) << '\n';
      if (!t.best.empty()) {
        char label[120];
        std::snprintf(label, sizeof label, "%s %.2f m", name.c_str(), t.best_length);
        scene.labelled_paths.emplace_back(label, t.best);
      }
      if (!t.all_clear) exit_code = 3;
    }
    char title[160];
    std::snprintf(title, sizeof title, "bench-planners %s: best path of each planner (optimum %.3f m, %d runs)",
                  p.name.c_str(), exact.length, runs);
    scene.title = title;
    if (auto st = render::RenderScene(scene, args.out_dir + "/" + p.name); !st.ok()) return ReportFailure(st.message(), kExitError);
    if (auto st = WriteBoxes(args.out_dir, p.name, instances, tally, true); !st.ok()) return ReportFailure(st.message(), kExitError);
    report["problems"].push_back(pj);
    report.Say("%s: optimum %.3f m, %d obstacle vertices -> %s (+ .png/.svg, _time.png, _ratio.png)\n", p.name.c_str(), exact.length,
               map.num_vertices(), log.c_str());
  }
  report.Say("wrote %s/summary.csv\n", args.out_dir.c_str());
  return report.Done(exit_code);
}

}  // namespace cairn::app
