// Moving-object filter chain (Allen et al. 1991): per-sample cost (target <= 2 us) and tracking
// error of the paper's local-frame filter next to Cartesian constant-velocity and
// constant-acceleration Kalman filters (best process noise from a grid) on the same simulated
// two-camera runs.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "cairn/perception/arc_length_filter.h"
#include "cairn/perception/streaming_track_filter.h"
#include "cairn/sim/track_simulation.h"

namespace {

using namespace cairn;

// `count` samples at 60 Hz of a 0.5 m circle at 0.3 rad/s with 2 mm noise (seeded).
std::vector<perception::TrackSample> NoisyCircle(int count) {
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 0.002);
  std::vector<perception::TrackSample> track;
  for (int k = 0; k < count; ++k) {
    const double t = k / 60.0, a = 0.3 * t;
    track.push_back({t, {0.5 * std::cos(a) + n(rng), 0.5 * std::sin(a) + n(rng), 0.05}});
  }
  return track;
}

void BM_FilterChainPerSample(benchmark::State& state) {
  // A 90-sample window (1.5 s at 60 Hz) of a noisy circle; each new sample re-runs the chain.
  const auto track = NoisyCircle(2000);
  const auto kaiser = perception::DesignKaiser(30, 0.05);
  size_t k = 90;
  for (auto _ : state) {
    std::vector<perception::TrackSample> window(track.begin() + (k - 90), track.begin() + k);
    auto p = perception::PredictTrack(window, 0.25, kaiser);
    benchmark::DoNotOptimize(p);
    if (++k >= track.size()) k = 90;
  }
}

// The same chain streaming: one new chord per sample, the stride re-chosen every 30 samples.
void BM_StreamingFilterPerSample(benchmark::State& state) {
  const auto track = NoisyCircle(200000);
  perception::StreamingTrackFilter filter(perception::DesignKaiser(30, 0.05), 90, 30);
  for (size_t k = 0; k < 90; ++k) static_cast<void>(filter.Add(track[k], 0.25));
  size_t k = 90;
  for (auto _ : state) {
    auto p = filter.Add(track[k], 0.25);
    benchmark::DoNotOptimize(p);
    if (++k >= track.size()) {
      state.PauseTiming();
      filter = perception::StreamingTrackFilter(perception::DesignKaiser(30, 0.05), 90, 30);
      for (k = 0; k < 90; ++k) static_cast<void>(filter.Add({track[k].t, track[k].p_W}, 0.25));
      state.ResumeTiming();
    }
  }
}

void TrackingError(benchmark::State& state, bool shadow) {
  sim::TrackSimulationOptions o;
  o.seconds = 20;
  o.shadow = shadow;
  sim::TrackSimulationResult r;
  for (auto _ : state) r = sim::SimulateTrack(o);
  state.counters["rms_raw_mm"] = 1e3 * r.rms_raw;
  state.counters["rms_paper_mm"] = 1e3 * r.rms_paper;
  state.counters["rms_kalman_cv_mm"] = 1e3 * r.rms_cv;
  state.counters["rms_kalman_ca_mm"] = 1e3 * r.rms_ca;
  state.counters["paper_over_best_kalman"] = r.rms_paper / std::min(r.rms_cv, r.rms_ca);
}
void BM_TrackingErrorWithShadow(benchmark::State& s) { TrackingError(s, true); }
void BM_TrackingErrorNoShadow(benchmark::State& s) { TrackingError(s, false); }

BENCHMARK(BM_FilterChainPerSample)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StreamingFilterPerSample)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TrackingErrorWithShadow)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_TrackingErrorNoShadow)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
