#include <cmath>

#include "cairn/geometry/polygon.h"
#include "cairn/services/stewart_messages.h"

namespace cairn::services {

using geometry::FullPrecision;

std::string_view ToString(QueryStatus status) {
  switch (status) {
    case QueryStatus::kOk: return "OK";
    case QueryStatus::kInvalidRequest: return "INVALID_REQUEST";
    case QueryStatus::kNoSolution: return "NO_SOLUTION";
  }
  return "INVALID_REQUEST";
}

std::optional<QueryStatus> QueryStatusFromString(std::string_view name) {
  for (auto s : {QueryStatus::kOk, QueryStatus::kInvalidRequest, QueryStatus::kNoSolution})
    if (ToString(s) == name) return s;
  return std::nullopt;
}

namespace {
// A plausible guess for Newton when the caller gives none: the preset's home, else the plate
// centred above the base at mid-stroke height.
geometry::PlatformPose DefaultGuess(const geometry::StewartPlatform& p) {
  if (p.home.p_BP.norm() > 0) return p.home;
  geometry::PlatformPose guess;
  guess.p_BP.z() = 0.5 * (p.leg_min + p.leg_max);
  return guess;
}
}  // namespace

StewartCheckReplyMsg HandleStewartCheck(const StewartCheckRequestMsg& request) {
  StewartCheckReplyMsg reply;
  reply.id = request.id;
  const auto& p = request.platform.platform;
  if (auto e = geometry::ValidatePlatform(p)) {
    reply.message = "platform: " + *e;
    return reply;
  }
  if (request.pose.has_value() == request.trajectory.has_value()) {
    reply.message = "give exactly one of pose and trajectory";
    return reply;
  }
  if (request.pose) {
    if (auto e = geometry::ValidatePose(*request.pose)) {
      reply.message = *e;
      return reply;
    }
    const auto L = geometry::LegLengths(p, *request.pose);
    reply.leg_lengths.assign(L.data(), L.data() + 6);
    reply.violations = geometry::CheckPose(p, *request.pose);
    reply.samples = 1;
  } else {
    if (auto e = geometry::ValidateTrajectory(*request.trajectory)) {
      reply.message = *e;
      return reply;
    }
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
  const auto& p = request.platform.platform;
  if (auto e = geometry::ValidatePlatform(p)) {
    reply.message = "platform: " + *e;
    return reply;
  }
  if (request.leg_lengths.size() != 6) {
    reply.message = "leg_lengths must have 6 entries, got " + std::to_string(request.leg_lengths.size());
    return reply;
  }
  geometry::LegVector legs;
  for (int i = 0; i < 6; ++i) {
    legs[i] = request.leg_lengths[i];
    if (!std::isfinite(legs[i]) || legs[i] <= 0) {
      reply.message = "leg_lengths[" + std::to_string(i) + "] must be finite and > 0, got " +
                      FullPrecision(legs[i]);
      return reply;
    }
  }
  geometry::PlatformPose guess = DefaultGuess(p);
  if (request.initial_pose) {
    if (auto e = geometry::ValidatePose(*request.initial_pose)) {
      reply.message = "initial_pose: " + *e;
      return reply;
    }
    guess = *request.initial_pose;
  }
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

}  // namespace cairn::services
