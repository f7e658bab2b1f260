#include "cairn/sim/track_simulation.h"

#include <gtest/gtest.h>

namespace cairn::sim {

namespace {

// A short run of the two-camera train: vision works end to end and prediction across the 0.25 s
// latency beats using the newest (delayed) measurement as it is.
TEST(TrackSimulationTest, PaperFilterBeatsTheDelayedRawSignal) {
  TrackSimulationOptions o;
  o.seconds = 8;
  o.shadow = false;
  const TrackSimulationResult r = SimulateTrack(o);
  EXPECT_EQ(r.frames, 480);
  EXPECT_GT(r.measurements, 300);
  EXPECT_LT(r.rms_triangulation, 0.08);
  ASSERT_GT(r.rows.size(), 100u);
  EXPECT_LT(r.rms_paper, 0.8 * r.rms_raw);
  EXPECT_GT(r.rms_cv, 0);
  EXPECT_GT(r.rms_ca, 0);
}

}  // namespace
}  // namespace cairn::sim
