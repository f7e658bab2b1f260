#include "cairn/planning/ompl_seeding.h"

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/samplers/UniformValidStateSampler.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

namespace cairn::planning {
namespace ob = ompl::base;

namespace {

// The path-length objective whose informed samplers (RRT*'s, BIT*'s, AIT*'s) are created inside
// the plan's Construct: they bypass the space's sampler allocator (allocDefaultStateSampler).
class SeededPathLength : public ob::PathLengthOptimizationObjective {
 public:
  SeededPathLength(const ob::SpaceInformationPtr& si, std::shared_ptr<OmplSeeding> seeding)
      : PathLengthOptimizationObjective(si), seeding_(std::move(seeding)) {}

  ob::InformedSamplerPtr allocInformedStateSampler(const ob::ProblemDefinitionPtr& problem,
                                                   unsigned int max_calls) const override {
    return seeding_->Construct([&] {
      return PathLengthOptimizationObjective::allocInformedStateSampler(problem, max_calls);
    });
  }

 private:
  std::shared_ptr<OmplSeeding> seeding_;
};

}  // namespace

std::shared_ptr<OmplSeeding> OmplSeeding::Make(std::uint32_t seed) {
  static std::once_flag quiet;
  std::call_once(
      quiet, [] { ompl::msg::noOutputHandler(); });  // OMPL's console chatter is not Cairn's output
  return std::shared_ptr<OmplSeeding>(new OmplSeeding(seed));
}

std::recursive_mutex& OmplSeeding::Mutex() {
  static std::recursive_mutex m;  // recursive: a valid-state sampler allocates a state sampler
  return m;
}

void OmplSeeding::Reseed() {
  // RNGSeedGenerator refuses 0; OMPL draws its own seeds from [1, 1e9].
  std::uniform_int_distribution<std::uint32_t> seed(1, 1000000000);
  ompl::RNG::setSeed(seed(seeds_));
}

void OmplSeeding::Install(ompl::geometric::SimpleSetup& ss) {
  // The space and its information keep the seeding alive; it holds nothing of theirs.
  const std::shared_ptr<OmplSeeding> self = shared_from_this();
  const ob::SpaceInformationPtr& si = ss.getSpaceInformation();
  ss.getStateSpace()->setStateSamplerAllocator([self](const ob::StateSpace* space) {
    return self->Construct([&] { return space->allocDefaultStateSampler(); });
  });
  si->setValidStateSamplerAllocator([self](const ob::SpaceInformation* info) {
    return self->Construct([&] {
      return ob::ValidStateSamplerPtr(std::make_shared<ob::UniformValidStateSampler>(info));
    });
  });
  ss.setOptimizationObjective(std::make_shared<SeededPathLength>(si, self));
}

}  // namespace cairn::planning
