#include "cairn/geometry/stewart_workspace.h"

#include <gtest/gtest.h>

#include <random>

namespace cairn::geometry {
namespace {

TEST(StewartWorkspaceTest, GridCellsAgreeWithThePoseCheck) {
  const StewartPlatform p = SpaceEmulatorPlatform();
  Eigen::Vector3d lo, hi;
  DefaultWorkspaceBox(p, &lo, &hi);
  const WorkspaceGrid g = ReachablePositions(p, Eigen::Vector3d::Zero(), lo, hi, 0.05);
  ASSERT_GT(g.nx, 0);
  EXPECT_GT(g.count, 100);
  EXPECT_NEAR(g.volume, g.count * 0.05 * 0.05 * 0.05, 1e-12);
  std::mt19937 rng(1);
  int reachable = 0;
  for (int s = 0; s < 3000; ++s) {
    const int i = rng() % g.nx, j = rng() % g.ny, k = rng() % g.nz;
    PlatformPose pose;
    pose.p_BP = g.Centre(i, j, k);
    EXPECT_EQ(g.At(i, j, k), CheckPose(p, pose).empty());
    reachable += g.At(i, j, k);
  }
  EXPECT_GT(reachable, 0);
  // The home position is inside; refining the grid changes the volume only a little.
  Eigen::Vector3d used_lo = hi, used_hi = lo;  // bounding box of the reachable cells
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        if (g.At(i, j, k)) {
          used_lo = used_lo.cwiseMin(g.Centre(i, j, k));
          used_hi = used_hi.cwiseMax(g.Centre(i, j, k));
        }
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(0.1);
  const WorkspaceGrid fine =
      ReachablePositions(p, Eigen::Vector3d::Zero(), used_lo - pad, used_hi + pad, 0.025);
  EXPECT_NEAR(fine.volume, g.volume, 0.15 * g.volume);
  // A tilted plate reaches less.
  const WorkspaceGrid tilted = ReachablePositions(p, {0.3, 0, 0}, lo, hi, 0.05);
  EXPECT_LT(tilted.volume, g.volume);
  // Refuses absurd grids instead of running for hours.
  EXPECT_EQ(ReachablePositions(p, Eigen::Vector3d::Zero(), lo, hi, 1e-4).nx, 0);
}

TEST(StewartWorkspaceTest, OrientationRangeBoundariesAreTight) {
  const StewartPlatform p = SpaceEmulatorPlatform();
  const OrientationRange r = OrientationRangeAt(p, p.home.p_BP, 1e-5);
  ASSERT_TRUE(r.feasible_at_zero);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_LT(r.min_angle[axis], 0);
    EXPECT_GT(r.max_angle[axis], 0);
    PlatformPose inside, outside;
    inside.p_BP = outside.p_BP = p.home.p_BP;
    inside.rpy[axis] = r.max_angle[axis] - 1e-4;
    outside.rpy[axis] = r.max_angle[axis] + 1e-4;
    EXPECT_TRUE(CheckPose(p, inside).empty()) << "axis " << axis;
    EXPECT_FALSE(CheckPose(p, outside).empty()) << "axis " << axis;
  }
  // Symmetric layout: roll range is symmetric to the tolerance.
  EXPECT_NEAR(r.max_angle[0], -r.min_angle[0], 1e-3);
}

}  // namespace
}  // namespace cairn::geometry
