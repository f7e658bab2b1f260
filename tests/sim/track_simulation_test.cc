#include "cairn/sim/track_simulation.h"

#include <gtest/gtest.h>

#include "common/sanitizers.h"

namespace cairn::sim {

namespace {

// A short run of the two-camera train: vision works end to end and prediction across the 0.25 s
// latency beats using the newest (delayed) measurement as it is.
TEST(TrackSimulationTest, PaperFilterBeatsTheDelayedRawSignal) {
  TrackSimulationOptions o;
  // Half the run under the sanitizers (every frame is rendered and matched: 90 s there); the filter
  // beats the raw signal after 4 s as well as after 8.
  o.seconds = cairn::testing::kUnderSanitizers ? 4 : 8;
  o.shadow = false;
  const TrackSimulationResult r = SimulateTrack(o);
  const int frames = static_cast<int>(60 * o.seconds);
  EXPECT_EQ(r.frames, frames);
  EXPECT_GT(r.measurements, frames * 5 / 8);
  EXPECT_LT(r.rms_triangulation, 0.08);
  ASSERT_GT(r.rows.size(), static_cast<size_t>(frames / 5));
  EXPECT_LT(r.rms_paper, 0.8 * r.rms_raw);
  EXPECT_GT(r.rms_cv, 0);
  EXPECT_GT(r.rms_ca, 0);
}

}  // namespace
}  // namespace cairn::sim
