// Reproducible OMPL plans without one plan at a time.
//
// OMPL 1.5.2 seeds every RNG it creates from one process-wide generator (RandomNumbers.cpp,
// RNGSeedGenerator): `RNG::setSeed` reseeds it, and each `RNG()` constructor draws the next seed.
// A plan is reproducible when the RNGs it creates draw from a generator in a known state. Cairn
// used to hold one process-wide lock for a whole plan (issue 34: a slow plan stopped every other
// planner). Now each plan reseeds OMPL's generator from its own sequence, and holds the lock only
// while OMPL creates RNGs for it: while its setup and planner are built, and in the allocators of
// every sampler OMPL creates later during solve (state, valid-state and informed samplers).
// The solve itself runs unlocked, alongside other plans.
#pragma once

#include <ompl/geometric/SimpleSetup.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <random>

namespace cairn::planning {

class OmplSeeding : public std::enable_shared_from_this<OmplSeeding> {
 public:
  /// A plan's seeding: the same `seed` gives the same sequence of OMPL generator states.
  static std::shared_ptr<OmplSeeding> Make(std::uint32_t seed);

  /// Runs `make` with OMPL's seed generator reseeded from this plan's next seed, holding the lock
  /// that every plan's RNG creation holds: whatever RNGs `make` creates get seeds that depend only
  /// on this plan's seed and how many Construct calls it made before.
  template <class F>
  decltype(auto) Construct(F&& make) {
    std::lock_guard<std::recursive_mutex> hold(Mutex());
    Reseed();
    return make();
  }

  /// Makes every sampler `ss` allocates later (state samplers of its space, valid-state samplers
  /// of its space information, informed samplers of its path-length objective) a Construct call.
  /// Call before the planner's setup; replaces the objective with an equal path-length objective.
  void Install(ompl::geometric::SimpleSetup& ss);

 private:
  explicit OmplSeeding(std::uint32_t seed) : seeds_(seed) {}
  static std::recursive_mutex& Mutex();
  void Reseed();  // holding Mutex()

  std::mt19937 seeds_;  // guarded by Mutex()
};

}  // namespace cairn::planning
