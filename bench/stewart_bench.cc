// Stewart platform kernels (issue targets on this 2-core machine): IK with all constraint checks
// <= 2 us per pose; Newton FK <= 20 us; all assemblies of a 3-3 platform <= 1 ms; a 42-parameter
// identification from 28 poses <= 0.5 s, next to the paper's perturbation-Jacobian scheme
// (2C/2: 11 CPU-hours per iteration on a SUN 3/260).
#include <benchmark/benchmark.h>

#include <random>

#include "common/octahedral_platform.h"
#include "cairn/geometry/stewart.h"
#include "cairn/geometry/stewart_calibration.h"

namespace cairn::geometry {
namespace {

std::vector<PlatformPose> Poses(const StewartPlatform& p, int n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<PlatformPose> out;
  for (int i = 0; i < n; ++i) {
    PlatformPose q = p.home;
    q.p_BP += 0.1 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    q.rpy += 0.15 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    out.push_back(q);
  }
  return out;
}

void BM_IkWithAllChecks(benchmark::State& state) {
  const StewartPlatform p = SpaceEmulatorPlatform();
  const auto poses = Poses(p, 256);
  size_t i = 0;
  for (auto _ : state) {
    auto v = CheckPose(p, poses[i++ & 255]);
    benchmark::DoNotOptimize(v);
  }
}

void BM_NewtonForward(benchmark::State& state) {
  const StewartPlatform p = SpaceEmulatorPlatform();
  const auto poses = Poses(p, 256);
  std::vector<LegVector> legs;
  for (const auto& q : poses) legs.push_back(LegLengths(p, q));
  size_t i = 0;
  for (auto _ : state) {
    auto s = ForwardNewton(p, legs[i++ & 255], p.home);
    benchmark::DoNotOptimize(s);
  }
}

StewartPlatform Octahedral() { return cairn::testing::OctahedralPlatform(); }

void BM_AllAssemblies33(benchmark::State& state) {
  const StewartPlatform p = Octahedral();
  const auto poses = Poses(p, 64);
  size_t i = 0, found = 0;
  for (auto _ : state) {
    const auto& q = poses[i++ & 63];
    auto all = ForwardAll(p, LegLengths(p, q), q);
    found += all.size();
  }
  state.counters["assemblies"] = static_cast<double>(found) / std::max<size_t>(1, i);
}

void Calibrate(benchmark::State& state, bool paper) {
  const StewartPlatform nominal = CalibrationStudyPlatform();
  CampaignOptions o;
  o.poses = 28;
  o.noise = true;
  const Campaign c = SimulateCampaign(nominal, o);
  double error = 0;
  for (auto _ : state) {
    const CalibrationResult r = paper ? CalibratePerturbation(nominal, c.measurements, 4)
                                      : CalibrateLegResiduals(nominal, c.measurements);
    error = (r.params.ToVector() - c.truth.ToVector()).norm();
    state.counters["iterations"] = r.iterations;
    state.counters["fk_solves"] = r.forward_solves;
  }
  state.counters["param_error"] = error;
}
void BM_Calibrate28_LegResidualLM(benchmark::State& s) { Calibrate(s, false); }
void BM_Calibrate28_PaperPerturbation(benchmark::State& s) { Calibrate(s, true); }

BENCHMARK(BM_IkWithAllChecks)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NewtonForward)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AllAssemblies33)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Calibrate28_LegResidualLM)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Calibrate28_PaperPerturbation)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cairn::geometry

BENCHMARK_MAIN();
