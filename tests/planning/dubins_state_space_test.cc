#include "cairn/planning/detail/dubins_state_space.h"

#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>

#include <cmath>
#include <random>

namespace cairn::planning::detail {
namespace {

namespace ob = ompl::base;

constexpr double kRho = 2.78;  // the Mule's turning radius (2A/1)

// A straight drive of 100 turning radii with both headings 2e-7 rad: OMPL 1.5.2's mod2pi snaps
// t = -2e-7 to 0 and its LSL self-check is then off by 100 * 2e-7 > 2e-6, so Debian's OMPL aborts
// (the crash `cairn bench-planners` met on the runway). Cairn's space answers the straight line.
TEST(DubinsStateSpace, ALongNearlyStraightMotionDoesNotAbort) {
  auto space = std::make_shared<DubinsStateSpace>(kRho);
  ob::ScopedState<ob::SE2StateSpace> a(space), b(space);
  a->setXY(0, 0), a->setYaw(2e-7);
  b->setXY(100 * kRho, 0), b->setYaw(2e-7);
  EXPECT_NEAR(space->distance(a.get(), b.get()), 100 * kRho, 1e-6);
  ob::ScopedState<ob::SE2StateSpace> mid(space);
  space->interpolate(a.get(), b.get(), 0.5, mid.get());
  EXPECT_NEAR(mid->getX(), 50 * kRho, 1e-6);
  EXPECT_NEAR(mid->getY(), 0, 1e-6);
  // The library itself on the same pair (the reason this class exists; if Debian's OMPL ever
  // carries the upstream fix, this expectation fails and the workaround can go).
  auto ompl_space = std::make_shared<ob::DubinsStateSpace>(kRho);
  EXPECT_DEATH(ompl_space->distance(a.get(), b.get()), "DUBINS_EPS");
}

// What OMPL's asserts meant to check, with a tolerance that grows with the path: integrating the
// chosen words from a arrives at b (position and heading), on seeded random pairs; and the length
// is never below the straight-line distance.
TEST(DubinsStateSpace, EveryPathArrivesAtItsGoal) {
  auto space = std::make_shared<DubinsStateSpace>(kRho);
  std::mt19937 rng(2001);
  std::uniform_real_distribution<double> xy(-100, 100), yaw(-M_PI, M_PI);
  ob::ScopedState<ob::SE2StateSpace> a(space), b(space), end(space);
  for (int k = 0; k < 20000; ++k) {
    a->setXY(xy(rng), xy(rng)), a->setYaw(yaw(rng));
    b->setXY(xy(rng), xy(rng)), b->setYaw(yaw(rng));
    if (k % 7 == 0) b->setYaw(a->getYaw());  // parallel headings: the straight-ish cases
    const auto path = space->Path(a.get(), b.get());
    space->Along(a.get(), path, 1.0, end.get());
    const double tolerance = 1e-6 * (1 + path.length()) * kRho;
    ASSERT_NEAR(end->getX(), b->getX(), tolerance) << "pair " << k;
    ASSERT_NEAR(end->getY(), b->getY(), tolerance) << "pair " << k;
    ASSERT_NEAR(std::remainder(end->getYaw() - b->getYaw(), 2 * M_PI), 0, 1e-6) << "pair " << k;
    ASSERT_GE(kRho * path.length(), std::hypot(b->getX() - a->getX(), b->getY() - a->getY()) - 1e-9);
  }
}

}  // namespace
}  // namespace cairn::planning::detail
