#pragma once
// OMPL's DubinsStateSpace without its aborting self-checks. Debian 12's OMPL 1.5.2 is built with
// assert() on, and its Dubins words check their own result to 2e-6 after mod2pi() has snapped an
// angle within 5e-7 of 2 pi to 0: for a long motion (distance p in turning radii) the check is off
// by up to p times that and fails, aborting the process (seen in `cairn bench-planners` on the
// runway, RRT* on the Dubins problem; the same request over DDS would abort cairnd). OMPL fixed the
// tolerance to (1 + p) * 1e-6 in 2024 (commit ee6820bd, after 1.6). This subclass computes the six
// words (Shkel & Lumelsky's classification as OMPL 1.5.2 writes it) without the asserts and
// overrides the two entry points that call them; everything else is OMPL's. Opt-in: includes OMPL.
#include <ompl/base/spaces/DubinsStateSpace.h>

namespace cairn::planning::detail {

class DubinsStateSpace : public ompl::base::DubinsStateSpace {
 public:
  using ompl::base::DubinsStateSpace::DubinsStateSpace;
  double distance(const ompl::base::State* a, const ompl::base::State* b) const override;
  void interpolate(const ompl::base::State* from, const ompl::base::State* to, double t,
                   ompl::base::State* state) const override;
  void interpolate(const ompl::base::State* from, const ompl::base::State* to, double t, bool& first_time,
                   DubinsPath& path, ompl::base::State* state) const override;
  /// The shortest Dubins path from a to b, as OMPL's dubins(a, b) but never aborting.
  DubinsPath Path(const ompl::base::State* a, const ompl::base::State* b) const;
  /// The state at fraction t of `path` from `from` (OMPL's integration along the words).
  void Along(const ompl::base::State* from, const DubinsPath& path, double t, ompl::base::State* state) const {
    ompl::base::DubinsStateSpace::interpolate(from, path, t, state);
  }
};

}  // namespace cairn::planning::detail
