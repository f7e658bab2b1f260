#include "cairn/perception/motion_energy.h"

#include <gtest/gtest.h>

#include <random>

namespace cairn::perception {
namespace {

GrayImage Frame(double cx, double cy, uint32_t seed) {
  GrayImage img;
  img.width = img.height = 96;
  img.pixels.assign(96 * 96, 0.4f);
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.0f, 0.005f);
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 96; ++x) {
      if (std::hypot(x - cx, y - cy) < 8) img.At(x, y) = 0.9f;
      img.At(x, y) += n(rng);
    }
  return img;
}

TEST(MotionEnergyTest, CentroidFollowsAMovingDisc) {
  // Disc moving right at 2 px/frame; frames t0, t1, t2.
  const auto c = MotionEnergyCentroid(Frame(40, 50, 1), Frame(42, 50, 2), Frame(44, 50, 3), 0.5, 1.0);
  ASSERT_TRUE(c.found);
  EXPECT_NEAR(c.centroid.x(), 42, 1.5);  // the middle frame's position
  EXPECT_NEAR(c.centroid.y(), 50, 1.5);
  EXPECT_GT(c.moving_pixels, 10);
  // A static scene has no motion energy (noise alone is eroded or below threshold).
  EXPECT_FALSE(MotionEnergyCentroid(Frame(42, 50, 4), Frame(42, 50, 5), Frame(42, 50, 6), 0.5, 1.0).found);
}

TEST(TriangulationTest, RecoversPointsAndRejectsDegenerateSetups) {
  const CameraMatrix P1 = LookAtCamera({-1, -2, 1}, {0, 0, 0}, 300, 128, 128);
  const CameraMatrix P2 = LookAtCamera({1, -2, 1}, {0, 0, 0}, 300, 128, 128);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d X(u(rng), u(rng), u(rng));
    const auto t = Triangulate(P1, Project(P1, X), P2, Project(P2, X));
    ASSERT_TRUE(t);
    EXPECT_LT((t->point - X).norm(), 1e-9);
    EXPECT_LT(t->reprojection_rms, 1e-8);
  }
  // One pixel of centroid error gives millimetres, and a residual that reports it.
  const Eigen::Vector3d X(0.1, 0.1, 0.0);
  const auto noisy = Triangulate(P1, Project(P1, X) + Eigen::Vector2d(1, 0), P2, Project(P2, X));
  ASSERT_TRUE(noisy);
  EXPECT_GT(noisy->reprojection_rms, 0.05);
  EXPECT_LT((noisy->point - X).norm(), 0.02);
  // The same camera twice: no baseline, no depth.
  EXPECT_FALSE(Triangulate(P1, Project(P1, X), P1, Project(P1, X)));
  EXPECT_FALSE(Triangulate(P1, Eigen::Vector2d(std::nan(""), 0), P2, Project(P2, X)));
}

}  // namespace
}  // namespace cairn::perception
