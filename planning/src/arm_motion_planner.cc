#include "cairn/planning/arm_motion_planner.h"

#include <chrono>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "cairn/planning/ompl_seeding.h"
#include "cairn/planning/ompl_setup.h"
#include "cairn/planning/sampling_planner.h"

namespace cairn::planning {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

using geometry::JointType;
using geometry::SerialChain;

// |o_j - o_{j-1}| of link j (1-based): sqrt(a² + d²) with d including a prismatic joint's q.
double LinkLength(const geometry::DhJoint& joint, double q) {
  const double d = joint.d + (joint.type == JointType::kPrismatic ? q : 0.0);
  return std::hypot(joint.a, d);
}

// Capsule clearance of configuration q minus the required clearance: >= 0 is valid.
class ClearanceMargin {
 public:
  ClearanceMargin(const SerialChain& chain, const ArmWorld& world, double clearance, double default_radius)
      : chain_(chain), world_(world), clearance_(clearance), radius_(default_radius) {}
  double operator()(const Eigen::VectorXd& q) const { return Clearance(q) - clearance_; }
  double Clearance(const Eigen::VectorXd& q) const {
    return world_.MinClearance(chain_, geometry::FramePoses(chain_, q), radius_);
  }
  const SerialChain& chain() const { return chain_; }

 private:
  const SerialChain& chain_;
  const ArmWorld& world_;
  double clearance_, radius_;
};

// Conservative advancement along qa -> qb: at t the margin m >= 0 holds on the whole interval
// [t, t + m / B] (no arm point moves more than (dt) B there, and clearance is 1-Lipschitz in the
// points' displacement), so the walk steps by m / B and every step it takes is certified. A walk
// that stalls (margin ~ 0: grazing contact) is refused, which is conservative.
struct Advance {
  bool clear = false;
  double last_valid = 0;  // fraction of the segment certified from qa
};
Advance AdvanceAlong(const ClearanceMargin& margin, const Eigen::VectorXd& qa, const Eigen::VectorXd& qb) {
  constexpr double kMinStep = 1e-7;  // of the segment: a stall
  constexpr int kMaxEvaluations = 20000;
  const double bound = SweepBound(margin.chain(), qa, qb);
  Advance out;
  if (!(bound > 0)) {  // no arm point moves (identical, or joints that move nothing)
    out.clear = margin(qa) >= 0;
    out.last_valid = out.clear ? 1 : 0;
    return out;
  }
  double t = 0;
  for (int k = 0; k < kMaxEvaluations; ++k) {
    const double m = margin(qa + t * (qb - qa));
    if (!(m >= 0)) return out;  // an invalid state at t (only possible at t = 0)
    const double step = m / bound;
    if (t + step >= 1) {
      out.clear = margin(qb) >= 0;
      out.last_valid = out.clear ? 1 : t;
      return out;
    }
    if (step < kMinStep) return out;
    t += step;
    out.last_valid = t;
  }
  return out;
}

class ArmMotionValidator : public ob::MotionValidator {
 public:
  ArmMotionValidator(const ob::SpaceInformationPtr& si, ClearanceMargin margin)
      : ob::MotionValidator(si), margin_(std::move(margin)) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    std::pair<ob::State*, double> unused{nullptr, 0};
    return checkMotion(a, b, unused);
  }
  bool checkMotion(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last_valid) const override {
    const int n = margin_.chain().dof();
    const Advance r = AdvanceAlong(margin_, JointState(a, n), JointState(b, n));
    if (!r.clear) {
      last_valid.second = r.last_valid;
      if (last_valid.first) si_->getStateSpace()->interpolate(a, b, r.last_valid, last_valid.first);
    }
    r.clear ? ++valid_ : ++invalid_;
    return r.clear;
  }

 private:
  ClearanceMargin margin_;
};

std::string Joints(const Eigen::VectorXd& q) {
  std::string s = "[";
  for (int i = 0; i < q.size(); ++i) s += (i ? ", " : "") + geometry::FullPrecision(q[i]);
  return s + "]";
}

}  // namespace

double SweepBound(const SerialChain& chain, const Eigen::VectorXd& qa, const Eigen::VectorXd& qb) {
  const int n = chain.dof();
  double bound = 0, reach = 0;  // reach: sum of link lengths beyond joint k (links k..n)
  for (int k = n - 1; k >= 0; --k) {
    const auto& joint = chain.joints[k];
    reach += std::max(LinkLength(joint, qa[k]), LinkLength(joint, qb[k]));
    const double dq = std::abs(qb[k] - qa[k]);
    bound += dq * (joint.type == JointType::kRevolute ? reach : 1.0);
  }
  return bound;
}

std::pair<Eigen::VectorXd, Eigen::VectorXd> JointBounds(const SerialChain& chain, const Eigen::VectorXd& q_start,
                                                        const Eigen::VectorXd& q_goal) {
  const int n = chain.dof();
  Eigen::VectorXd lo(n), hi(n);
  for (int i = 0; i < n; ++i) {
    if (!chain.limits.empty()) {
      lo[i] = chain.limits[i].first, hi[i] = chain.limits[i].second;
    } else {
      const double half = chain.joints[i].type == JointType::kRevolute ? M_PI : 1.0;
      lo[i] = -half, hi[i] = half;
    }
    lo[i] = std::min({lo[i], q_start[i], q_goal[i]});
    hi[i] = std::max({hi[i], q_start[i], q_goal[i]});
    if (!(hi[i] > lo[i])) hi[i] = lo[i] + 1e-9;  // OMPL wants a box of positive volume
  }
  return {lo, hi};
}

Eigen::VectorXd JointState(const ob::State* state, int dof) {
  const auto* v = state->as<ob::RealVectorStateSpace::StateType>();
  return Eigen::Map<const Eigen::VectorXd>(v->values, dof);
}

std::unique_ptr<og::SimpleSetup> MakeArmSetup(const SerialChain& chain, const ArmWorld& world,
                                              const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal,
                                              double clearance, double default_radius) {
  const int n = chain.dof();
  auto space = std::make_shared<ob::RealVectorStateSpace>(n);
  const auto [lo, hi] = JointBounds(chain, q_start, q_goal);
  ob::RealVectorBounds bounds(n);
  for (int i = 0; i < n; ++i) bounds.setLow(i, lo[i]), bounds.setHigh(i, hi[i]);
  space->setBounds(bounds);
  auto ss = std::make_unique<og::SimpleSetup>(space);
  const auto si = ss->getSpaceInformation();
  const ClearanceMargin margin(chain, world, clearance, default_radius);
  ss->setStateValidityChecker([margin, n](const ob::State* s) { return margin(JointState(s, n)) >= 0; });
  si->setMotionValidator(std::make_shared<ArmMotionValidator>(si, margin));
  ob::ScopedState<> s(space), g(space);
  for (int i = 0; i < n; ++i) s[i] = q_start[i], g[i] = q_goal[i];
  ss->setStartAndGoalStates(s, g);
  ss->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  return ss;
}

Status CheckArmProblem(const SerialChain& chain, const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal,
                       const ArmPlanOptions& o) {
  CAIRN_RETURN_IF_ERROR(CheckSamplingRequest(o.planner, o.time_limit, o.seed));
  if (!(o.clearance >= 0 && o.clearance <= 100))
    return Error{"clearance must be in [0, 100] m, got " + geometry::FullPrecision(o.clearance)};
  if (!(o.check_step > 0 && o.check_step <= 1) || !(o.default_radius >= 0 && o.default_radius <= 100))
    return Error{"check_step must be in (0, 1] m and default_radius in [0, 100] m"};
  CAIRN_RETURN_IF_ERROR(geometry::ValidateChain(chain));
  for (const auto* q : {&q_start, &q_goal}) {
    const std::string name = q == &q_start ? "q_start" : "q_goal";
    CAIRN_RETURN_IF_ERROR(geometry::ValidateJointVector(chain, *q, name));
    for (int i = 0; i < chain.dof() && !chain.limits.empty(); ++i)
      if (!((*q)[i] >= chain.limits[i].first && (*q)[i] <= chain.limits[i].second))
        return Error{name + "[" + std::to_string(i) + "] = " + geometry::FullPrecision((*q)[i]) +
                     " is outside the joint limits [" + geometry::FullPrecision(chain.limits[i].first) + ", " +
                     geometry::FullPrecision(chain.limits[i].second) + "]"};
  }
  return Status();
}

namespace {

// START_IN_COLLISION / GOAL_IN_COLLISION for an end whose capsules come closer than the clearance.
std::optional<ArmPlanResult> CheckEndClearances(const ClearanceMargin& margin, const Eigen::VectorXd& q_start,
                                                const Eigen::VectorXd& q_goal, double clearance) {
  for (const auto* q : {&q_start, &q_goal}) {
    const double c = margin.Clearance(*q);
    if (c >= clearance) continue;
    const bool start = q == &q_start;
    ArmPlanResult r;
    r.status = start ? QueryStatus::kStartInCollision : QueryStatus::kGoalInCollision;
    r.message = std::string(start ? "q_start " : "q_goal ") + Joints(*q) + " has clearance " + geometry::FullPrecision(c) +
                " m, below the required " + geometry::FullPrecision(clearance) + " m";
    return r;
  }
  return std::nullopt;
}

// One of OMPL's planners in joint space (MakeArmSetup), its path re-checked densely.
class OmplArmPlanner final : public ArmPlanner {
 public:
  explicit OmplArmPlanner(std::string name) : name_(std::move(name)) {}
  const std::string& name() const override { return name_; }
  bool spends_budget() const override { return true; }
  ArmPlanResult Solve(const ArmMotionProblem& problem, const PlanBudget& budget) const override;

 private:
  std::string name_;
};

ArmPlanResult OmplArmPlanner::Solve(const ArmMotionProblem& p, const PlanBudget& budget) const {
  const SerialChain& chain = *p.chain;
  const ClearanceMargin margin(chain, *p.world, p.clearance, p.default_radius);
  if (auto refused = CheckEndClearances(margin, p.q_start, p.q_goal, p.clearance)) return *refused;
  ArmPlanResult r;
  const double time_limit = budget.Seconds();
  const auto seeding = OmplSeeding::Make(p.seed);
  const auto setup = seeding->Construct(
      [&] { return MakeArmSetup(chain, *p.world, p.q_start, p.q_goal, p.clearance, p.default_radius); });
  og::SimpleSetup& ss = *setup;
  seeding->Install(ss);
  seeding->Construct([&] {
    ss.setPlanner(MakeSamplingPlanner(name_, ss.getSpaceInformation()));
    ss.setup();  // the planner's and simplifier's RNGs, nearest-neighbour structures
  });
  const ob::PlannerStatus status = ss.solve(time_limit);
  r.planning_time = ss.getLastPlanComputationTime();
  if (status != ob::PlannerStatus::EXACT_SOLUTION || !ss.haveSolutionPath()) {
    r.status = QueryStatus::kTimeout;
    std::ostringstream limit;
    limit << time_limit;
    r.message = name_ + " found no exact solution within " + limit.str() + " s (" + status.asString() + ")";
    return r;
  }
  if (p.simplify) ss.simplifySolution();
  const og::PathGeometric& path = ss.getSolutionPath();
  const int n = chain.dof();
  for (size_t i = 0; i < path.getStateCount(); ++i) r.waypoints.push_back(JointState(path.getState(i), n));
  r.waypoints.front() = p.q_start, r.waypoints.back() = p.q_goal;
  for (size_t i = 1; i < r.waypoints.size(); ++i) r.length += (r.waypoints[i] - r.waypoints[i - 1]).norm();

  // The reply's own re-check, independent of what OMPL sampled: states along every segment no
  // more than check_step of arm motion apart (at most 100,000 states in all).
  double total_bound = 0;
  for (size_t i = 1; i < r.waypoints.size(); ++i) total_bound += SweepBound(chain, r.waypoints[i - 1], r.waypoints[i]);
  const double step = std::max(p.check_step, total_bound / 100000);
  r.min_clearance = std::numeric_limits<double>::infinity();
  for (size_t i = 1; i < r.waypoints.size(); ++i) {
    const Eigen::VectorXd& a = r.waypoints[i - 1];
    const Eigen::VectorXd& b = r.waypoints[i];
    const int k = std::max(1, static_cast<int>(std::ceil(SweepBound(chain, a, b) / step)));
    for (int s = i == 1 ? 0 : 1; s <= k; ++s) {
      r.min_clearance = std::min(r.min_clearance, margin.Clearance(a + (b - a) * (static_cast<double>(s) / k)));
      ++r.checked_states;
    }
  }
  if (r.waypoints.size() == 1) r.min_clearance = margin.Clearance(p.q_start), r.checked_states = 1;
  r.status = QueryStatus::kOk;
  r.message = name_ + " found a path of " + std::to_string(r.waypoints.size()) + " waypoints" +
              (p.simplify ? " (simplified)" : "") + "; re-checked at " + std::to_string(r.checked_states) + " states";
  return r;
}

}  // namespace

const PlannerRegistry<ArmPlanner>& ArmPlanners() {
  static const PlannerRegistry<ArmPlanner> registry = [] {
    PlannerRegistry<ArmPlanner> r;
    for (const auto& name : SamplingPlannerNames()) r.Add(std::make_unique<OmplArmPlanner>(name));
    return r;
  }();
  return registry;
}

std::optional<ArmPlanResult> CheckArmPlan(const SerialChain& chain, const ArmWorld& world, const Eigen::VectorXd& q_start,
                                          const Eigen::VectorXd& q_goal, const ArmPlanOptions& o) {
  if (Status bad = CheckArmProblem(chain, q_start, q_goal, o); !bad.ok()) {
    ArmPlanResult r;
    r.message = bad.message();
    return r;
  }
  return CheckEndClearances(ClearanceMargin(chain, world, o.clearance, o.default_radius), q_start, q_goal, o.clearance);
}

ArmMotionProblem MakeArmProblem(const SerialChain& chain, const ArmWorld& world, const Eigen::VectorXd& q_start,
                                const Eigen::VectorXd& q_goal, const ArmPlanOptions& o) {
  ArmMotionProblem p;
  p.chain = &chain, p.world = &world;
  p.q_start = q_start, p.q_goal = q_goal;
  p.seed = o.seed, p.simplify = o.simplify;
  p.clearance = o.clearance, p.default_radius = o.default_radius, p.check_step = o.check_step;
  return p;
}

ArmPlanResult PlanArmMotion(const SerialChain& chain, const ArmWorld& world, const Eigen::VectorXd& q_start,
                            const Eigen::VectorXd& q_goal, const ArmPlanOptions& o) {
  if (Status bad = CheckArmProblem(chain, q_start, q_goal, o); !bad.ok()) {
    ArmPlanResult r;
    r.message = bad.message();
    return r;
  }
  return ArmPlanners().Find(o.planner)->Solve(MakeArmProblem(chain, world, q_start, q_goal, o), PlanBudget{o.time_limit});
}

}  // namespace cairn::planning
