// Stereo on Middlebury Cones (450 x 375): Cairn's Walsh matcher (2D/2; target <= 10 ms on one
// core, the paper needed 4-15 s for 256 x 256) next to OpenCV's StereoBM and StereoSGBM in the same
// run, and their accuracy at the pixels where the Walsh matcher reports a disparity.
#include <benchmark/benchmark.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "cairn/perception/walsh_stereo.h"
#include "cairn/render/image_io.h"

namespace {

using namespace cairn;

struct Cones {
  perception::GrayImage L, R, G, M;
  cv::Mat l8, r8;
  perception::GrayImage walsh;
};

const Cones& Data() {
  static const Cones c = [] {
    Cones c;
    std::string e, d = std::string(CAIRN_SOURCE_DIR) + "/data/external/middlebury/cones/";
    c.L = *render::LoadGrayPng(d + "cones_left.png");
    c.R = *render::LoadGrayPng(d + "cones_right.png");
    c.G = *render::LoadGrayPng(d + "cones_gt.png");
    c.M = *render::LoadGrayPng(d + "cones_mask.png");
    auto to8 = [](const perception::GrayImage& g) {
      cv::Mat m(g.height, g.width, CV_8U);
      for (int y = 0; y < g.height; ++y)
        for (int x = 0; x < g.width; ++x) m.at<uint8_t>(y, x) = cv::saturate_cast<uint8_t>(g.at(x, y));
      return m;
    };
    cv::setNumThreads(1);  // one core, like the Walsh matcher
    c.l8 = to8(c.L);
    c.r8 = to8(c.R);
    perception::WalshStereoOptions o;
    o.max_disparity = 64;
    c.walsh = perception::MatchWalshStereo(c.L, c.R, o).disparity;
    return c;
  }();
  return c;
}

// Share within 1 px of the ground truth at the Walsh feature pixels (non-occluded, known).
void Accuracy(benchmark::State& state, const std::function<float(int, int)>& disparity) {
  const auto& c = Data();
  int n = 0, w1 = 0, valid = 0;
  for (int y = 0; y < c.G.height; ++y)
    for (int x = 0; x < c.G.width; ++x) {
      if (c.walsh.at(x, y) <= 0 || c.G.at(x, y) <= 0 || c.M.at(x, y) <= 0) continue;
      ++n;
      const float d = disparity(x, y);
      if (d > 0) ++valid;
      w1 += d > 0 && std::abs(d - c.G.at(x, y)) <= 1;
    }
  state.counters["within_1px_at_walsh_features"] = double(w1) / n;
  state.counters["valid_at_walsh_features"] = double(valid) / n;
}

void BM_CairnWalsh(benchmark::State& state) {
  const auto& c = Data();
  perception::WalshStereoOptions o;
  o.max_disparity = 64;
  o.threads = static_cast<int>(state.range(0));
  perception::StereoResult r;
  for (auto _ : state) r = perception::MatchWalshStereo(c.L, c.R, o);
  Accuracy(state, [&](int x, int y) { return r.disparity.at(x, y); });
  state.counters["matches"] = r.stats.matches;
}

// OpenCV's matchers with state.range(0) threads (its parallel_for_ over row stripes).
void OpenCv(benchmark::State& state, cv::Ptr<cv::StereoMatcher> m) {
  const auto& c = Data();
  cv::Mat disp;
  cv::setNumThreads(static_cast<int>(state.range(0)));
  for (auto _ : state) m->compute(c.l8, c.r8, disp);
  cv::setNumThreads(1);
  Accuracy(state, [&](int x, int y) { return disp.at<int16_t>(y, x) / 16.0f; });
}
void BM_OpenCvStereoBM(benchmark::State& s) { OpenCv(s, cv::StereoBM::create(64, 9)); }
void BM_OpenCvStereoSGBM(benchmark::State& s) {
  OpenCv(s, cv::StereoSGBM::create(0, 64, 5, 8 * 25, 32 * 25, 1, 0, 10, 100, 2, cv::StereoSGBM::MODE_SGBM));
}

// Argument: threads (1, then 2). scripts/bench runs these with repetitions in random interleaving,
// so that the two sides see the same machine (this VM's speed drifts by a third between minutes).
BENCHMARK(BM_CairnWalsh)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenCvStereoBM)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenCvStereoSGBM)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
