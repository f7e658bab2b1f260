#include "cairn/perception/arc_length_filter.h"

#include <gtest/gtest.h>

#include <random>

namespace cairn::perception {
namespace {

TEST(ArcLengthFilterTest, MomentsOfThePapersExample) {
  // s0 = 1, sigma = 0.4 (the figures; Figure 8 of the paper).
  const double s1 = 0.4 * RiceMeanFactor(1.0 / 0.4);
  EXPECT_NEAR(s1, 1.0845, 5e-5);
  double integral = 0, mean = 0, second = 0;
  for (double s = 5e-5; s < 10; s += 1e-4) {
    const double f = RiceDensity(s, 1.0, 0.4);
    integral += f * 1e-4;
    mean += s * f * 1e-4;
    second += s * s * f * 1e-4;
  }
  EXPECT_NEAR(integral, 1.0, 1e-8);  // f(s) integrates to 1
  EXPECT_NEAR(mean, s1, 1e-8);       // eq. 12
  EXPECT_NEAR(second, 1.32, 1e-8);   // eq. 14: s0^2 + 2 sigma^2
  const auto e = EstimateArcLength(s1, std::sqrt(1.32));
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->s0, 1.0, 1e-10);
  EXPECT_NEAR(e->sigma, 0.4, 1e-10);
}

TEST(ArcLengthFilterTest, InversionOverTheRangeAndEdges) {
  for (double sigma : {0.01, 0.1, 0.4, 1.0, 3.0}) {
    const double s1 = sigma * RiceMeanFactor(2.0 / sigma);
    const auto e = EstimateArcLength(s1, std::sqrt(4.0 + 2 * sigma * sigma));
    ASSERT_TRUE(e);
    EXPECT_NEAR(e->s0, 2.0, 1e-8 * std::max(1.0, sigma)) << "sigma " << sigma;
    EXPECT_NEAR(e->sigma, sigma, 1e-8 * std::max(1.0, sigma));
  }
  EXPECT_NEAR(RiceMomentRatio(0.0), 2 / std::sqrt(M_PI), 1e-12);
  EXPECT_EQ(EstimateArcLength(1.0, 1.5)->s0, 0.0);  // pure noise
  EXPECT_EQ(EstimateArcLength(1.0, 1.0)->sigma, 0.0);  // no noise
  EXPECT_FALSE(EstimateArcLength(std::nan(""), 1.0));
  EXPECT_FALSE(EstimateArcLength(0.0, 1.0));
}

TEST(ArcLengthFilterTest, SampledNoisyStepsRecoverS0) {
  // Rice samples: |(s0 + n_t, n_n)| with Gaussian noise; the raw mean overestimates s0.
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.4);
  double m1 = 0, m2 = 0;
  const int N = 400000;
  for (int i = 0; i < N; ++i) {
    const double s = std::hypot(1.0 + n(rng), n(rng));
    m1 += s / N;
    m2 += s * s / N;
  }
  EXPECT_GT(m1, 1.07);  // the bias the paper's Figure 12 shows
  const auto e = EstimateArcLength(m1, std::sqrt(m2));
  EXPECT_NEAR(e->s0, 1.0, 0.01);
  EXPECT_NEAR(e->sigma, 0.4, 0.01);
}

TEST(ArcLengthFilterTest, KaiserDesignMatchesThePaper) {
  const KaiserWindow w = DesignKaiser(30, 0.05);
  EXPECT_EQ(w.order, 30);  // the paper's M = 30
  EXPECT_NEAR(w.beta, 0.5842 * std::pow(9.0, 0.4) + 0.07886 * 9, 1e-12);
  double sum = 0;
  for (double v : w.weights) sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_EQ(w.weights.size(), 31u);
  EXPECT_NEAR(w.weights.front(), w.weights.back(), 1e-15);  // symmetric
  EXPECT_NEAR(DesignKaiser(60, 0.05).beta, 0.1102 * (60 - 8.7), 1e-12);
}

std::vector<TrackSample> Circle(double radius, double speed, double hz, double duration,
                                double noise, uint32_t seed, double t0 = 0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  std::vector<TrackSample> out;
  for (double t = t0; t <= t0 + duration + 1e-9; t += 1.0 / hz) {
    const double a = speed * t / radius;
    out.push_back({t, {radius * std::cos(a) + n(rng), radius * std::sin(a) + n(rng), 0.1}});
  }
  return out;
}

TEST(PredictTrackTest, ConstantCurvaturePredictionErrorIsBoundedByTheNoise) {
  const KaiserWindow w = DesignKaiser(30, 0.05);
  const double R = 0.5, v = 0.15, tau = 0.25;
  for (double noise : {0.0, 0.002}) {
    double worst = 0;
    for (uint32_t seed = 1; seed <= 5; ++seed) {
      const auto samples = Circle(R, v, 60, 2.0, noise, seed);
      const auto p = PredictTrack(samples, tau, w);
      ASSERT_TRUE(p) << p.message();
      const double t = samples.back().t + tau, a = v * t / R;
      const Eigen::Vector3d truth(R * std::cos(a), R * std::sin(a), 0.1);
      worst = std::max(worst, (p->position - truth).norm());
      if (noise == 0) {
        EXPECT_NEAR(p->curvature, 1 / R, 0.01);
        EXPECT_NEAR(p->velocity.head<2>().norm(), v, 1e-3);
      }
    }
    // Within a few noise sigmas after 0.25 s (37 mm of travel) of extrapolation.
    EXPECT_LT(worst, noise == 0 ? 1e-3 : 4 * noise) << "noise " << noise;
  }
  std::string error;
  error = PredictTrack({{0, {0, 0, 0}}, {1, {1, 0, 0}}}, 0.1, w).message();
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("at least 3"), std::string::npos);
}

TEST(AlphaBetaGammaTest, BridgesDroppedSamples) {
  AlphaBetaGamma f(0.5, 0.4, 0.1);
  const Eigen::Vector3d v(0.15, -0.05, 0.0);
  double worst_gap = 0;
  for (int k = 0; k <= 240; ++k) {
    const double t = k / 60.0;
    if (k < 120 || k > 150) f.Update(t, v * t);  // half a second of vision missing
    if (k > 120 && k <= 150) {
      // The servo still needs set-points every 30 ms.
      worst_gap = std::max(worst_gap, (f.PredictAt(t) - v * t).norm());
    }
  }
  EXPECT_LT(worst_gap, 1e-3);
  EXPECT_LT((f.PredictAt(4.0) - v * 4.0).norm(), 1e-5);
}

}  // namespace
}  // namespace cairn::perception

#include "cairn/perception/streaming_track_filter.h"

namespace cairn::perception {
namespace {

std::vector<TrackSample> NoisyCircle(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.002);
  std::vector<TrackSample> track;
  for (int k = 0; k < count; ++k) {
    const double t = k / 60.0, a = 0.3 * t;
    track.push_back({t, {0.5 * std::cos(a) + noise(rng), 0.5 * std::sin(a) + noise(rng), 0.05 + 0.01 * t}});
  }
  return track;
}

// With the stride re-chosen every sample the streaming chain is PredictTrack on the same window.
TEST(StreamingTrackFilter, EqualsTheBatchChainOnTheSameWindow) {
  const auto track = NoisyCircle(400, 3);
  const auto w = DesignKaiser(30, 0.05);
  StreamingTrackFilter f(w, 90, 1);
  int compared = 0;
  for (size_t k = 0; k < track.size(); ++k) {
    const auto s = f.Add(track[k], 0.25);
    const size_t lo = k + 1 > 90 ? k + 1 - 90 : 0;
    const std::vector<TrackSample> window(track.begin() + lo, track.begin() + k + 1);
    const auto b = PredictTrack(window, 0.25, w);
    ASSERT_EQ(s.ok(), b.ok()) << k;
    if (!s) continue;
    EXPECT_EQ(s->stride, b->stride) << k;
    EXPECT_LT((s->position - b->position).norm(), 1e-12) << k;
    EXPECT_NEAR(s->curvature, b->curvature, 1e-12) << k;
    ++compared;
  }
  EXPECT_GT(compared, 390);
}

// Restriding only every 30 samples changes nothing while the stride stays put, and the filter
// still predicts a constant-curvature track within the noise.
TEST(StreamingTrackFilter, AmortisedRestrideStaysAccurate) {
  const auto track = NoisyCircle(600, 4);
  const auto w = DesignKaiser(30, 0.05);
  StreamingTrackFilter f(w, 90, 30);
  double worst = 0, worst_batch = 0;
  for (size_t k = 0; k < track.size(); ++k) {
    const auto p = f.Add(track[k], 0.25);
    if (!p || k < 120) continue;
    const double t = track[k].t + 0.25, a = 0.3 * t;
    const Eigen::Vector3d truth(0.5 * std::cos(a), 0.5 * std::sin(a), 0.05 + 0.01 * t);
    worst = std::max(worst, (p->position - truth).norm());
    const std::vector<TrackSample> window(track.begin() + (k + 1 - 90), track.begin() + k + 1);
    const auto b = PredictTrack(window, 0.25, w);
    worst_batch = std::max(worst_batch, (b->position - truth).norm());
  }
  // 2 mm noise, 0.25 s ahead: within a few noise sigmas, and no worse than the batch chain.
  EXPECT_LT(worst, 0.015);
  EXPECT_LE(worst, 1.05 * worst_batch) << worst << " vs batch " << worst_batch;
  EXPECT_FALSE(f.Add({track.back().t, {0, 0, 0}}, 0.25).ok());  // time must increase
  EXPECT_FALSE(f.Add({track.back().t + 1, {NAN, 0, 0}}, 0.25).ok());
  EXPECT_EQ(f.size(), 90);
}

}  // namespace
}  // namespace cairn::perception
