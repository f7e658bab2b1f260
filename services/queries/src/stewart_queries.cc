#include <cassert>
#include <cmath>
#include <tuple>

#include "cairn/geometry/polygon.h"
#include "cairn/services/stewart_queries.h"

namespace cairn::services {

using geometry::FullPrecision;

namespace {
// A plausible guess for Newton when the caller gives none: the preset's home, else the plate
// centred above the base at mid-stroke height.
geometry::PlatformPose DefaultGuess(const geometry::StewartPlatform& p) {
  if (p.home.p_BP.norm() > 0) return p.home;
  geometry::PlatformPose guess;
  guess.p_BP.z() = 0.5 * (p.leg_min + p.leg_max);
  return guess;
}
Status ValidPlatform(const geometry::StewartPlatform& p) {
  if (Status e = geometry::ValidatePlatform(p); !e.ok()) return Error{"platform: " + e.message()};
  return Status();
}

// A work bound of the paper's perturbation scheme: it solves the forward kinematics of every pose
// in every iteration, about 0.1 ms per pose-iteration here (10,000 poses x 100 iterations took
// 103 s).
constexpr double kMaxPerturbationWork = 50000;

}  // namespace

// The Stewart requests' rules: a valid platform, then each query's own (exactly one of pose and
// trajectory; six positive leg lengths; 7-10000 measurements, a known method within its work
// budget; a finite orientation, resolution and box).
Status Validate(const StewartCheckRequestMsg& request, const QueryContext&) {
  CAIRN_RETURN_IF_ERROR(ValidPlatform(request.platform.platform));
  if (request.pose.has_value() == request.trajectory.has_value()) return Error{"give exactly one of pose and trajectory"};
  if (request.pose) return geometry::ValidatePose(*request.pose);
  return geometry::ValidateTrajectory(*request.trajectory);
}

Status Validate(const StewartFkRequestMsg& request, const QueryContext&) {
  CAIRN_RETURN_IF_ERROR(ValidPlatform(request.platform.platform));
  if (request.leg_lengths.size() != 6)
    return Error{"leg_lengths must have 6 entries, got " + std::to_string(request.leg_lengths.size())};
  for (size_t i = 0; i < 6; ++i)
    if (!std::isfinite(request.leg_lengths[i]) || request.leg_lengths[i] <= 0)
      return Error{"leg_lengths[" + std::to_string(i) + "] must be finite and > 0, got " +
                   FullPrecision(request.leg_lengths[i])};
  if (request.initial_pose)
    if (Status e = geometry::ValidatePose(*request.initial_pose); !e.ok()) return Error{"initial_pose: " + e.message()};
  return Status();
}

Status Validate(const StewartCalibrateRequestMsg& request, const QueryContext&) {
  CAIRN_RETURN_IF_ERROR(ValidPlatform(request.platform.platform));
  if (request.measurements.size() < 7 || request.measurements.size() > 10000)
    return Error{"need 7 to 10000 measurements (42 parameters, 6 equations per pose), got " +
                 std::to_string(request.measurements.size())};
  for (size_t k = 0; k < request.measurements.size(); ++k) {
    const auto& m = request.measurements[k];
    if (Status e = geometry::ValidatePose(m.pose); !e.ok())
      return Error{"measurement " + std::to_string(k) + ": " + e.message()};
    if (!m.readings.allFinite() || (m.readings.array() <= 0).any())
      return Error{"measurement " + std::to_string(k) + ": leg_lengths must be finite and > 0"};
  }
  if (request.max_iterations < 1 || request.max_iterations > 100) return Error{"max_iterations must be in [1, 100]"};
  if (request.method != "leg_residual" && request.method != "perturbation")
    return Error{"method must be \"leg_residual\" or \"perturbation\", got \"" + request.method + "\""};
  const double work = static_cast<double>(request.measurements.size()) * request.max_iterations;
  if (request.method == "perturbation" && work > kMaxPerturbationWork)
    return Error{"perturbation calibration work, measurements x max_iterations = " + geometry::FullPrecision(work) +
                 ", exceeds " + geometry::FullPrecision(kMaxPerturbationWork) +
                 " (about 5 s); give fewer measurements or iterations, or method \"leg_residual\""};
  return Status();
}

Status Validate(const StewartWorkspaceRequestMsg& request, const QueryContext&) {
  CAIRN_RETURN_IF_ERROR(ValidPlatform(request.platform.platform));
  if (!request.rpy.allFinite()) return Error{"rpy must be finite"};
  if (!(std::isfinite(request.resolution) && request.resolution > 0))
    return Error{"resolution must be finite and > 0, got " + FullPrecision(request.resolution)};
  if (request.box) {
    const auto& [lo, hi] = *request.box;  // min, max
    if (!lo.allFinite() || !hi.allFinite() || (hi - lo).minCoeff() <= 0)
      return Error{"box must be finite with min < max on every axis"};
  }
  if (request.orientation_at && !request.orientation_at->allFinite()) return Error{"orientation_at must be finite"};
  return Status();
}

StewartCheckReplyMsg HandleStewartCheck(const StewartCheckRequestMsg& request) {
  StewartCheckReplyMsg reply;
  reply.id = request.id;
  assert(request.pose.has_value() != request.trajectory.has_value() && "Validate runs first (Answer<Q>)");
  const auto& p = request.platform.platform;
  if (request.pose) {
    const auto L = geometry::LegLengths(p, *request.pose);
    reply.leg_lengths.assign(L.data(), L.data() + 6);
    reply.violations = geometry::CheckPose(p, *request.pose);
    reply.samples = 1;
  } else {
    const auto check = geometry::CheckTrajectory(p, *request.trajectory);
    reply.violations = check.violations;
    reply.samples = check.samples;
    const double t = check.feasible ? geometry::TrajectoryDuration(*request.trajectory)
                                    : check.violations.front().time;
    const auto L = geometry::LegLengths(p, geometry::TrajectoryPose(*request.trajectory, t));
    reply.leg_lengths.assign(L.data(), L.data() + 6);
  }
  reply.feasible = reply.violations.empty();
  reply.status = QueryStatus::kOk;
  reply.message = reply.feasible ? "all constraints satisfied"
                                 : std::to_string(reply.violations.size()) + " constraint(s) violated";
  return reply;
}

StewartFkReplyMsg HandleStewartFk(const StewartFkRequestMsg& request) {
  StewartFkReplyMsg reply;
  reply.id = request.id;
  assert(request.leg_lengths.size() == 6 && "Validate(StewartFkRequestMsg) runs first (Answer<Q>)");
  const auto& p = request.platform.platform;
  geometry::LegVector legs;
  for (int i = 0; i < 6; ++i) legs[i] = request.leg_lengths[i];
  const geometry::PlatformPose guess = request.initial_pose ? *request.initial_pose : DefaultGuess(p);
  if (request.all) {
    reply.poses = geometry::ForwardAll(p, legs, guess);
  } else if (auto s = geometry::ForwardNewton(p, legs, guess)) {
    reply.poses = {*s};
  }
  if (reply.poses.empty()) {
    reply.status = QueryStatus::kNoSolution;
    reply.message = request.all ? "no real assembly has these leg lengths"
                                : "Newton did not converge from the initial pose (no assembly "
                                  "nearby, or none at all); try \"all\": true";
    return reply;
  }
  reply.status = QueryStatus::kOk;
  reply.message = std::to_string(reply.poses.size()) + " assembl" +
                  (reply.poses.size() == 1 ? "y" : "ies") + ", nearest first";
  return reply;
}

StewartCalibrateReplyMsg HandleStewartCalibrate(const StewartCalibrateRequestMsg& request) {
  StewartCalibrateReplyMsg reply;
  reply.id = request.id;
  const auto& p = request.platform.platform;
  const geometry::CalibrationResult r =
      request.method == "perturbation" ? geometry::CalibratePerturbation(p, request.measurements, request.max_iterations)
                                       : geometry::CalibrateLegResiduals(p, request.measurements, request.max_iterations);
  reply.params = r.params;
  reply.iterations = r.iterations;
  reply.converged = r.converged;
  reply.rms_history = r.rms_history;
  reply.forward_solves = r.forward_solves;
  if (!reply.params.ToVector().allFinite() || r.rms_history.empty()) {
    reply.status = QueryStatus::kNoSolution;
    reply.message = "identification failed (forward kinematics did not converge at a measured pose)";
    return reply;
  }
  reply.status = QueryStatus::kOk;
  reply.message = std::string(r.converged ? "converged" : "iteration limit reached") + " after " +
                  std::to_string(r.iterations) + " iterations, final RMS " +
                  FullPrecision(r.rms_history.back());
  return reply;
}

StewartWorkspaceReplyMsg HandleStewartWorkspace(const StewartWorkspaceRequestMsg& request) {
  StewartWorkspaceReplyMsg reply;
  reply.id = request.id;
  const auto& p = request.platform.platform;
  Eigen::Vector3d lo, hi;
  geometry::DefaultWorkspaceBox(p, &lo, &hi);
  if (request.box) lo = request.box->min, hi = request.box->max;
  if (!lo.allFinite() || !hi.allFinite() || (hi - lo).minCoeff() <= 0) {
    reply.message = "box must be finite with min < max on every axis";
    return reply;
  }
  reply.grid = geometry::ReachablePositions(p, request.rpy, lo, hi, request.resolution);
  if (reply.grid.nx == 0) {
    reply.message = "grid too large: more than 4e6 cells; coarsen the resolution or shrink the box";
    return reply;
  }
  if (request.orientation_at) {
    reply.orientation_range = geometry::OrientationRangeAt(p, *request.orientation_at);
  }
  reply.status = QueryStatus::kOk;
  reply.message = std::to_string(reply.grid.count) + " reachable cells";
  return reply;
}

}  // namespace cairn::services
