// Walsh stereo (Adjouadi et al. 2D/2): kernel properties, a rendered pair with known depth, and
// Middlebury Cones against its ground truth.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "cairn/perception/walsh_stereo.h"
#include "cairn/render/image_io.h"

namespace cairn::perception {
namespace {

TEST(Walsh, SequencyOrderedKernelIsOrthogonalWithISignChanges) {
  for (int n : {4, 8, 16}) {
    for (int i = 0; i < n; ++i) {
      int changes = 0;
      for (int j = 1; j < n; ++j) changes += WalshKernel(n, i, j) != WalshKernel(n, i, j - 1);
      EXPECT_EQ(changes, i) << "n " << n << " row " << i;  // sequency = row index
      for (int k = 0; k < n; ++k) {
        int dot = 0;
        for (int j = 0; j < n; ++j) dot += WalshKernel(n, i, j) * WalshKernel(n, k, j);
        EXPECT_EQ(dot, i == k ? n : 0);
      }
    }
    std::mt19937 rng(n);
    std::vector<double> x(n);
    for (auto& v : x) v = std::uniform_real_distribution<double>(0, 255)(rng);
    const auto fast = SequencyWalsh(x);
    for (int i = 0; i < n; ++i) {
      double direct = 0;  // eq. 10
      for (int j = 0; j < n; ++j) direct += WalshKernel(n, i, j) * x[j];
      EXPECT_NEAR(fast[i], direct, 1e-9);
    }
  }
}

// A rectified pair rendered analytically: a striped background plane at Z = 4 m and a striped
// box at Z = 2 m in front of it, f = 400 px, B = 0.1 m (disparities 10 and 20 px exactly).
struct Scene {
  double f = 400, B = 0.1, cx = 160, cy = 60;
  std::vector<double> edges_bg, edges_fg;  // world x of stripe edges
  std::vector<float> shade_bg, shade_fg;
  double box_x0 = -0.25, box_x1 = 0.2, Zb = 4.0, Zf = 2.0;
  explicit Scene(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> w(0.04, 0.12), g(20, 235);
    for (double x = -3; x < 3; x += w(rng)) edges_bg.push_back(x), shade_bg.push_back(float(g(rng)));
    for (double x = box_x0; x < box_x1; x += w(rng) / 2) edges_fg.push_back(x), shade_fg.push_back(float(g(rng)));
  }
  static float Shade(const std::vector<double>& e, const std::vector<float>& s, double x) {
    const size_t i = std::upper_bound(e.begin(), e.end(), x) - e.begin();
    return i == 0 ? s.front() : s[i - 1];
  }
  // Gray level and depth seen by a camera at x = cam_x through image column u.
  std::pair<float, double> Ray(double cam_x, double u) const {
    const double dir = (u - cx) / f;
    const double xf = cam_x + dir * Zf;
    if (xf >= box_x0 && xf < box_x1) return {Shade(edges_fg, shade_fg, xf), Zf};
    return {Shade(edges_bg, shade_bg, cam_x + dir * Zb), Zb};
  }
  GrayImage Render(double cam_x, int W, int H) const {
    GrayImage img{W, H, std::vector<float>(size_t(W) * H)};
    for (int x = 0; x < W; ++x) {
      float v = 0;
      for (int s = 0; s < 8; ++s) v += Ray(cam_x, x + (s + 0.5) / 8.0).first / 8;  // anti-aliased
      for (int y = 0; y < H; ++y) img.data[size_t(y) * W + x] = v;
    }
    return img;
  }
};

TEST(WalshStereo, RenderedPairGivesDepthWithinQuantisationAtTheEdges) {
  const Scene sc(2);
  const int W = 320, H = 120;
  // Right camera at x = +B: a point at column u_left appears at u_left - f B / Z.
  const GrayImage L = sc.Render(0.0, W, H), R = sc.Render(sc.B, W, H);
  WalshStereoOptions o;
  o.max_disparity = 32;
  o.sigma = 0.5;
  ASSERT_TRUE(ValidateStereo(L, R, o).ok());
  const auto r = MatchWalshStereo(L, R, o);
  ASSERT_GT(r.stats.matches, 20 * H);
  int checked = 0, within = 0, at_edges = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const float d = r.disparity.at(x, y);
      if (d <= 0) continue;
      ++checked;
      const double Z = sc.Ray(0.0, x + 0.5).second, d_true = sc.f * sc.B / Z;
      const double Z_est = sc.f * sc.B / d;
      // Integer disparities: one pixel of quantisation -> |Z_est - Z| <= Z - f B / (d_true + 1).
      const double bound = sc.f * sc.B / (d_true - 1) - Z;
      within += std::abs(Z_est - Z) <= bound;
      // Features sit on rendered stripe edges (the window's centre within 2 px of an edge).
      bool edge = false;
      for (int dx = -2; dx <= 2 && !edge; ++dx) edge |= sc.Ray(0.0, x + dx).first != sc.Ray(0.0, x + dx + 1).first;
      at_edges += edge;
    }
  EXPECT_GT(double(within) / checked, 0.95) << within << "/" << checked;
  EXPECT_GT(double(at_edges) / checked, 0.98) << at_edges << "/" << checked;
  // Depth from the pinhole model.
  const auto pts = DisparityToPoints(r.disparity, {sc.f, sc.B, sc.cx, sc.cy});
  ASSERT_EQ(static_cast<int>(pts.size()), checked);
}

// Middlebury 2003 Cones (quarter size): measured 21,553 left features, 62.9 % of the reference
// row's features matched, 92.9 % of evaluated matches within 1 px, 94.3 % within 2 px of the
// ground truth (non-occluded pixels with known disparity). Floors a little below.
TEST(WalshStereo, MiddleburyConesAgainstGroundTruth) {
  const std::string d = std::string(CAIRN_SOURCE_DIR) + "/data/external/middlebury/cones/";
  std::string error;
  auto L = render::LoadGrayPng(d + "cones_left.png");
  auto R = render::LoadGrayPng(d + "cones_right.png");
  auto G = render::LoadGrayPng(d + "cones_gt.png");
  auto M = render::LoadGrayPng(d + "cones_mask.png");
  ASSERT_TRUE(L && R && G && M) << L.message() << R.message() << G.message() << M.message();
  WalshStereoOptions o;
  o.max_disparity = 64;
  const auto r = MatchWalshStereo(*L, *R, o);
  int evaluated = 0, w1 = 0, w2 = 0;
  for (size_t i = 0; i < r.disparity.data.size(); ++i) {
    const float v = r.disparity.data[i];
    if (v <= 0 || G->data[i] <= 0 || M->data[i] <= 0) continue;
    ++evaluated;
    w1 += std::abs(v - G->data[i]) <= 1;
    w2 += std::abs(v - G->data[i]) <= 2;
  }
  std::printf("Cones: features %d / %d, matches %d, evaluated %d, <=1px %.3f, <=2px %.3f, %.1f ms\n",
              r.stats.features_left, r.stats.features_right, r.stats.matches, evaluated, double(w1) / evaluated,
              double(w2) / evaluated, r.stats.milliseconds);
  EXPECT_GT(r.stats.features_left, 20000);
  EXPECT_GT(double(r.stats.matches) / std::min(r.stats.features_left, r.stats.features_right), 0.60);
  EXPECT_GT(double(w1) / evaluated, 0.91);
  EXPECT_GT(double(w2) / evaluated, 0.93);
}

// Speed-ups keep the matcher's output bit for bit (issue "Performance as users see it"): FNV-1a
// digests of the disparity maps on Cones, windows 4, 8 and 16, with and without the Gaussian, on
// one thread and two, as the straightforward one-thread matcher of commit 942ce21 computed them.
TEST(WalshStereo, DisparityBitsAreThoseOfTheReferenceMatcher) {
  const std::string d = std::string(CAIRN_SOURCE_DIR) + "/data/external/middlebury/cones/";
  auto L = render::LoadGrayPng(d + "cones_left.png");
  auto R = render::LoadGrayPng(d + "cones_right.png");
  ASSERT_TRUE(L && R);
  auto digest = [](const GrayImage& g) {
    uint64_t h = 1469598103934665603ULL;
    for (float v : g.data) {
      uint32_t bits;
      std::memcpy(&bits, &v, 4);
      for (int k = 0; k < 4; ++k) h = (h ^ ((bits >> (8 * k)) & 0xff)) * 1099511628211ULL;
    }
    return h;
  };
  struct Case {
    int window;
    double sigma;
    uint64_t expected;
  };
  for (const Case& c : {Case{8, 1.0, 0xbbbd9d7e403b2ea4ULL}, Case{4, 1.0, 0xb06a31ac0382193bULL},
                      Case{16, 1.0, 0x90cc741ac4994034ULL}, Case{8, 0.0, 0x13f65bdcb10e40d7ULL}}) {
    WalshStereoOptions o;
    o.max_disparity = 64;
    o.window = c.window;
    o.sigma = c.sigma;
    for (int threads : {1, 2}) {
      o.threads = threads;
      const uint64_t got = digest(MatchWalshStereo(*L, *R, o).disparity);
      EXPECT_EQ(got, c.expected) << "window " << c.window << ", sigma " << c.sigma << ", threads " << threads;
    }
  }
}

TEST(WalshStereo, BadInputIsRejectedAndPfmRoundTrips) {
  GrayImage a{64, 8, std::vector<float>(64 * 8, 1.0f)}, b{63, 8, std::vector<float>(63 * 8, 1.0f)};
  WalshStereoOptions o;
  o.max_disparity = 16;
  EXPECT_FALSE(ValidateStereo(a, b, o).ok());
  o.window = 5;
  EXPECT_FALSE(ValidateStereo(a, a, o).ok());
  o.window = 8;
  GrayImage nan = a;
  nan.data[7] = NAN;
  EXPECT_FALSE(ValidateStereo(a, nan, o).ok());
  o.max_disparity = 100;
  EXPECT_FALSE(ValidateStereo(a, a, o).ok());
  for (size_t i = 0; i < a.data.size(); ++i) a.data[i] = float(i % 97);
  const std::string path = ::testing::TempDir() + "/d.pfm";
  {
    const auto st = render::WritePfm(a, path);
    ASSERT_TRUE(st.ok()) << st.message();
  }
  auto back = render::ReadPfm(path);
  ASSERT_TRUE(back) << back.message();
  EXPECT_EQ(back->data, a.data);
  EXPECT_FALSE(render::LoadGrayPng("/nonexistent.png").ok());
}

}  // namespace
}  // namespace cairn::perception
