// Handlers of the arm queries, each with its normalisation and its one validation (arm_queries.h).
#include <cassert>
#include <cmath>
#include <limits>
#include <sstream>

#include "cairn/geometry/arm_presets.h"
#include "cairn/geometry/generalized_inverse.h"
#include "cairn/geometry/polygon.h"
#include "cairn/geometry/singularity.h"
#include "cairn/geometry/state_transfer.h"
#include "cairn/perception/world_model.h"
#include "cairn/planning/arm_motion_planner.h"
#include "cairn/services/arm_queries.h"
#include "cairn/services/handlers.h"
#include "cairn/services/map_service.h"
#include "cairn/services/world.h"

namespace cairn::services {
namespace {

template <typename Reply>
Reply Invalid(const std::string& id, const std::string& message) {
  Reply r;
  r.id = id;
  r.status = QueryStatus::kInvalidRequest;
  r.message = message;
  return r;
}

std::vector<geometry::SymbolicDhJoint> TextOf(const geometry::SerialChain& c) {
  std::vector<geometry::SymbolicDhJoint> out;
  for (const auto& j : c.joints) out.push_back({j.type, geometry::FullPrecision(j.d), geometry::FullPrecision(j.theta), geometry::FullPrecision(j.a), geometry::FullPrecision(j.alpha)});
  return out;
}

// The obstacles of an arm request (null_space_step, arm_plan) as an ArmWorld, under the work and
// range limits of docs/queries.md: FCL's GJK/EPA asserts on shapes many orders of magnitude apart
// (a sphere of radius 1e300 next to a 5 cm capsule), so sizes and positions are bounded here,
// before any shape reaches FCL; counts bound the work of one evaluation.
struct ArmObstacleSet {
  const std::vector<planning::SphereObstacle>& spheres;
  const std::vector<planning::BoxObstacle>& boxes;
  const std::vector<NullSpaceStepRequestMsg::CraterColumn>& craters;
  const std::vector<MovingObstacleMsg>& moving;
  double horizon;  // moving obstacles as spheres at their predicted positions every 0.1 s up to here
};

// The limits above, and each shape's own validity.
Status CheckArmObstacles(const ArmObstacleSet& set) {
  constexpr double kMaxShapeSize = 1000, kMaxShapeCoordinate = 1e5;
  constexpr size_t kMaxShapes = 10000;
  if (!(set.horizon >= 0 && set.horizon <= 60))
    return Error{"moving_horizon must be in [0, 60] s, got " + geometry::FullPrecision(set.horizon)};
  const size_t predicted = set.moving.size() * static_cast<size_t>(set.horizon / 0.1 + 1);
  const size_t shapes = set.spheres.size() + set.boxes.size() + set.craters.size() + predicted;
  if (shapes > kMaxShapes)
    return Error{"more than " + std::to_string(kMaxShapes) + " obstacle shapes (spheres + boxes + craters + " +
                 "moving obstacles x horizon / 0.1 s), got " + std::to_string(shapes)};
  for (size_t i = 0; i < set.spheres.size(); ++i) {
    const auto& sphere = set.spheres[i];
    if (!sphere.center_0.allFinite() || !(sphere.radius >= 0) || !(sphere.radius <= kMaxShapeSize) ||
        !(sphere.center_0.cwiseAbs().maxCoeff() <= kMaxShapeCoordinate))
      return Error{"spheres[" + std::to_string(i) + "] needs a finite centre within 1e5 m and radius in [0, 1000] m, got radius " +
                   geometry::FullPrecision(sphere.radius)};
  }
  for (size_t i = 0; i < set.boxes.size(); ++i) {
    const auto& box = set.boxes[i];
    if (!box.X_0B.matrix().allFinite() || !(box.size.minCoeff() > 0) || !(box.size.maxCoeff() <= kMaxShapeSize) ||
        !(box.X_0B.translation().cwiseAbs().maxCoeff() <= kMaxShapeCoordinate))
      return Error{"boxes[" + std::to_string(i) + "] needs a finite centre within 1e5 m and sizes in (0, 1000] m"};
  }
  for (size_t i = 0; i < set.craters.size(); ++i) {
    const auto& c = set.craters[i];
    geometry::Ring ring;
    for (const auto& p : c.polygon) ring.push_back({p.x(), p.y()});
    if (Status e = geometry::ValidatePolygon(ring, static_cast<int>(i)); !e.ok()) return Error{"craters: " + e.message()};
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = -lo;
    for (const auto& p : c.polygon) lo = lo.cwiseMin(p.head<2>()), hi = hi.cwiseMax(p.head<2>());
    if (!((hi - lo).maxCoeff() <= kMaxShapeSize) || !(lo.cwiseAbs().maxCoeff() <= kMaxShapeCoordinate) ||
        !(hi.cwiseAbs().maxCoeff() <= kMaxShapeCoordinate) || !(c.z_hi - c.z_lo <= kMaxShapeSize) ||
        !(std::abs(c.z_lo) <= kMaxShapeCoordinate) || !(std::abs(c.z_hi) <= kMaxShapeCoordinate))
      return Error{"craters[" + std::to_string(i) + "]: extent must stay within 1000 m and coordinates within 1e5 m"};
    if (!std::isfinite(c.z_lo) || !std::isfinite(c.z_hi) || !(c.z_lo < c.z_hi))
      return Error{"craters[" + std::to_string(i) + "]: need finite z_lo < z_hi, got " + geometry::FullPrecision(c.z_lo) + ", " +
                   geometry::FullPrecision(c.z_hi)};
  }
  for (size_t i = 0; i < set.moving.size(); ++i)
    CAIRN_RETURN_IF_ERROR(ValidateMovingObstacle(set.moving[i], static_cast<int>(i)));
  return Status();
}

// The shapes of a set that passed CheckArmObstacles.
void AddArmObstacles(const ArmObstacleSet& set, planning::ArmWorld* world) {
  for (const auto& sphere : set.spheres) world->AddSphere(sphere);
  for (const auto& box : set.boxes) world->AddBox(box);
  for (const auto& c : set.craters) world->AddPrism(c.polygon, c.z_lo, c.z_hi);
  for (const auto& m : set.moving)
    for (double tau = 0; tau <= set.horizon + 1e-9; tau += 0.1) world->AddSphere({PredictMovingObstacle(m, tau), m.radius});
}

// cairnd's tracks as moving obstacles of radius `radius`, for requests with use_tracks.
void AddTracks(const QueryContext& context, double radius, std::vector<MovingObstacleMsg>* moving) {
  if (!context.world) return;
  for (auto o : context.world->moving_obstacles()) {
    o.radius = radius;
    moving->push_back(o);
  }
}

}  // namespace

Status ResolveArmPreset(ArmChainMsg* m) {
  if (!m->preset.empty()) {
    auto preset = geometry::ArmPreset(m->preset);
    if (!preset) {
      return Error{"unknown arm preset \"" + m->preset + "\" (known: puma600_planar, rr1207, stanford, puma560)"};
    }
    m->chain = *preset;
    m->text = TextOf(m->chain);
    m->has_names = false;
    m->preset.clear();  // resolved: the table is the chain now
  }
  if (m->text.size() != m->chain.joints.size()) m->text = TextOf(m->chain);
  return Status();
}

namespace {
Status ValidateArmChain(const ArmChainMsg& m) {
  if (Status e = geometry::ValidateChain(m.chain); !e.ok()) return Error{"chain: " + e.message()};
  return Status();
}
}  // namespace

Status ResolveArmChain(ArmChainMsg* m) {
  CAIRN_RETURN_IF_ERROR(ResolveArmPreset(m));
  return ValidateArmChain(*m);
}

// ---- state_transfer (Wegerif et al. 1D/1) ----

namespace {
// The discrete problem of a request that passed the shape checks of Validate: a continuous
// system sampled with a zero-order hold over T, or the discrete one as given.
geometry::StateTransferProblem StateTransferProblemOf(const StateTransferRequestMsg& r) {
  geometry::StateTransferProblem p;
  p.system = r.Ad && r.Bd ? geometry::DiscreteSystem{*r.Ad, *r.Bd} : geometry::ZeroOrderHold(*r.A, *r.B, r.T);
  p.x0 = r.x0;
  p.xf = r.xf;
  p.steps = r.steps;
  p.metric_state = r.metric_state;
  p.metric_input = r.metric_input;
  p.inverse = r.inverse == "pseudo" ? geometry::InverseKind::kPseudo : geometry::InverseKind::kWeighted;
  return p;
}
}  // namespace

Status Validate(const StateTransferRequestMsg& r, const QueryContext&) {
  if (r.Ad && r.Bd) {
  } else if (r.A && r.B) {
    if (!(r.T > 0) || !std::isfinite(r.T)) return Error{"T must be a positive sampling time, got " + geometry::FullPrecision(r.T)};
    if (r.A->rows() != r.A->cols() || r.B->rows() != r.A->rows() || r.A->rows() == 0 || r.B->cols() == 0)
      return Error{"A must be square and B must have as many rows as A"};
    if (!r.A->allFinite() || !r.B->allFinite()) return Error{"A and B must be finite"};
  } else {
    return Error{"give A, B and T (continuous) or Ad and Bd (discrete)"};
  }
  if (r.inverse != "weighted" && r.inverse != "pseudo")
    return Error{"inverse must be \"weighted\" or \"pseudo\", got \"" + r.inverse + "\""};
  return geometry::ValidateStateTransfer(StateTransferProblemOf(r));
}

StateTransferReplyMsg Handle(const StateTransferRequestMsg& r, const QueryContext&) {
  using Reply = StateTransferReplyMsg;
  const geometry::StateTransferProblem p = StateTransferProblemOf(r);
  const auto s = geometry::SolveStateTransfer(p);
  Reply out;
  out.id = r.id;
  out.inputs = s.inputs;
  out.Ad = p.system.Ad;
  out.Bd = p.system.Bd;
  out.rank = s.rank;
  out.x_final = s.x_final;
  const double miss = (s.x_final - r.xf).norm();
  const int n = static_cast<int>(p.system.Ad.rows());
  if (s.rank < n) {
    out.status = QueryStatus::kNoSolution;
    out.message = "not controllable in " + std::to_string(r.steps) + " steps (rank " + std::to_string(s.rank) +
                  " < " + std::to_string(n) + "): inputs are the least-squares answer, missing xf by " + geometry::FullPrecision(miss);
  } else {
    out.status = QueryStatus::kOk;
    out.message = std::string(p.inverse == geometry::InverseKind::kWeighted ? "weighted generalized inverse"
                                                                             : "pseudo-inverse") +
                  ", rank " + std::to_string(s.rank) + ", |x(k1) - xf| = " + geometry::FullPrecision(miss);
  }
  return out;
}

// ---- null_space_step (Doty 1B/1) ----

namespace {
// The desired tool velocity: as given, or toward the target at target_gain, capped at max_speed.
Eigen::VectorXd DesiredVelocity(const NullSpaceStepRequestMsg& r, const Eigen::Isometry3d& X_0E) {
  if (r.velocity) return *r.velocity;
  Eigen::Vector3d v = r.target_gain * (*r.target - X_0E.translation());
  if (v.norm() > r.max_speed) v *= r.max_speed / v.norm();
  Eigen::VectorXd xe = Eigen::VectorXd::Zero(r.task == planning::TaskKind::kPosition ? 3 : 6);
  xe.head<3>() = v;
  return xe;
}

// The request's own obstacle points, their distances filled in where left 0.
std::vector<planning::ObstaclePoint> GivenObstaclePoints(const NullSpaceStepRequestMsg& r) {
  std::vector<planning::ObstaclePoint> points = r.obstacles;
  for (auto& o : points)
    if (o.distance == 0 && o.p_0.allFinite() && o.obstacle_0.allFinite()) o.distance = (o.p_0 - o.obstacle_0).norm();
  return points;
}
}  // namespace

Status Normalize(NullSpaceStepRequestMsg* r, const QueryContext& context) {
  CAIRN_RETURN_IF_ERROR(ResolveArmPreset(&r->chain));
  if (r->use_tracks) AddTracks(context, r->track_radius, &r->moving_obstacles), r->use_tracks = false;
  if (!r->octree.empty()) {
    auto path = ResolveMapFile(context, r->octree);
    if (!path) return Error{"octree: " + path.message()};
    r->octree = *path;
  }
  return Status();
}

Status Validate(const NullSpaceStepRequestMsg& r, const QueryContext&) {
  CAIRN_RETURN_IF_ERROR(ValidateArmChain(r.chain));
  const auto& c = r.chain.chain;
  CAIRN_RETURN_IF_ERROR(geometry::ValidateJointVector(c, r.q));
  if (!r.velocity) {
    if (!r.target) return Error{"give the desired tool \"velocity\" or a \"target\" position"};
    if (!r.target->allFinite()) return Error{"target is not finite"};
    if (!(r.target_gain > 0) || !(r.max_speed > 0) || !std::isfinite(r.target_gain) || !std::isfinite(r.max_speed))
      return Error{"target_gain and max_speed must be positive"};
  }
  for (size_t i = 0; i < r.skin.size(); ++i) {
    const auto& s = r.skin[i];
    if (s.link < 1 || s.link > c.dof() || !s.p_L.allFinite() || !s.n_L.allFinite() || !(s.n_L.norm() > 0) ||
        !std::isfinite(s.range) || s.range < 0)
      return Error{"skin[" + std::to_string(i) + "]: needs link in 1.." + std::to_string(c.dof()) +
                   ", finite position, non-zero normal and range >= 0 (got range " + geometry::FullPrecision(s.range) + ")"};
  }
  CAIRN_RETURN_IF_ERROR(CheckArmObstacles({r.spheres, r.boxes, r.craters, r.moving_obstacles, r.moving_horizon}));
  // The velocity, the given points and the gains (the points derived from the skin and the
  // shapes are made valid).
  return planning::ValidateAvoidance(c, r.q, DesiredVelocity(r, geometry::FramePoses(c, r.q).back()), r.task,
                                     GivenObstaclePoints(r), r.gains);
}

NullSpaceStepReplyMsg Handle(const NullSpaceStepRequestMsg& r, const QueryContext&) {
  using Reply = NullSpaceStepReplyMsg;
  const auto& c = r.chain.chain;
  const auto X_0F = geometry::FramePoses(c, r.q);
  const Eigen::VectorXd xe = DesiredVelocity(r, X_0F.back());
  planning::ArmWorld world;
  AddArmObstacles({r.spheres, r.boxes, r.craters, r.moving_obstacles, r.moving_horizon}, &world);
  if (!r.octree.empty())
    if (Status e = world.LoadOctree(r.octree); !e.ok()) return Invalid<Reply>(r.id, e.message());
  std::vector<planning::ObstaclePoint> points = GivenObstaclePoints(r);
  const auto skin = planning::ObstaclePointsFromSkin(c, X_0F, r.skin, r.gains.sensing_range);
  points.insert(points.end(), skin.begin(), skin.end());
  const auto shapes = world.ObstaclePoints(c, X_0F, r.gains.sensing_range);
  points.insert(points.end(), shapes.begin(), shapes.end());
  const auto step = planning::ComputeNullSpaceStep(c, r.q, xe, r.task, points, r.gains);
  Reply out;
  out.id = r.id;
  out.status = QueryStatus::kOk;
  out.joint_rates = step.qdot;
  out.mode = static_cast<int>(step.mode);
  out.task_residual = step.task_residual;
  out.min_clearance = world.size() ? std::min(step.min_clearance, world.MinClearance(c, X_0F)) : step.min_clearance;
  out.obstacles_used = step.obstacles_used;
  static const char* kModes[4] = {"", "mode 1: no obstacle in range, moving to the goal",
                                  "mode 2: obstacle in range, task kept, redundancy used",
                                  "mode 3: obstacle too close, task given up as needed"};
  out.message = kModes[out.mode];
  return out;
}

// ---- singularity (Doty 2B/1) ----

Status Normalize(SingularityRequestMsg* r, const QueryContext&) { return ResolveArmPreset(&r->chain); }

Status Validate(const SingularityRequestMsg& r, const QueryContext&) {
  CAIRN_RETURN_IF_ERROR(ValidateArmChain(r.chain));
  const auto& c = r.chain.chain;
  const int n = c.dof();
  const int frame = r.frame.value_or(n);
  if (frame < 0 || frame > n) return Error{"frame must be in 0.." + std::to_string(n) + ", got " + std::to_string(frame)};
  if (r.weights && (r.weights->size() != 6 || !r.weights->allFinite() || !(r.weights->minCoeff() > 0)))
    return Error{"weights must be six positive numbers (the diagonal of S)"};
  if (!r.symbolic && !r.q) return Error{"q is required (or set \"symbolic\": true)"};
  if (r.chain.has_names && !r.symbolic) return Error{"the chain names symbolic parameters; set \"symbolic\": true"};
  if (r.symbolic && n > 6) return Error{"symbolic analysis is for non-redundant chains (n <= 6), got " + std::to_string(n)};
  if (r.q && !r.chain.has_names) CAIRN_RETURN_IF_ERROR(geometry::ValidateJointVector(c, *r.q));
  return Status();
}

SingularityReplyMsg Handle(const SingularityRequestMsg& r, const QueryContext&) {
  using Reply = SingularityReplyMsg;
  const auto& c = r.chain.chain;
  const int frame = r.frame.value_or(c.dof());
  Reply out;
  out.id = r.id;
  if (r.q && !r.chain.has_names) {
    out.jacobian = geometry::Jacobian(c, *r.q, frame, frame);
    const auto a = geometry::AnalyzeSingularity(out.jacobian, r.weights.value_or(Eigen::VectorXd()));
    out.numeric = true;
    out.rank = a.rank;
    out.singular = a.singular;
    out.det_weighted = a.det_weighted;
    for (const auto& m : a.minors) out.minors.push_back({m.rows, m.det, m.singular, ""});
  }
  if (r.symbolic) {
    const auto s = geometry::AnalyzeSingularitySymbolic(r.chain.text, c.limits, frame, frame);
    if (!s) return Invalid<Reply>(r.id, s.message());
    out.jacobian_expr = s->jacobian;
    out.det_weighted_expr = s->det_weighted;
    out.surface = s->surface;
    if (out.minors.empty())
      for (const auto& m : s->minors) out.minors.push_back({m.rows, 0, false, m.expr});
    else
      for (size_t k = 0; k < s->minors.size() && k < out.minors.size(); ++k) out.minors[k].expr = s->minors[k].expr;
  }
  out.status = QueryStatus::kOk;
  out.message = std::string("Jacobian at frame ") + std::to_string(frame) +
                (out.numeric ? ", rank " + std::to_string(out.rank) + (out.singular ? " (singular)" : " (regular)") : "") +
                (r.symbolic ? ", surface of singularity: " + out.surface : "");
  return out;
}

// ---- workspace_map (Doty 2B/1, Zhuang et al. 2B/2) ----

namespace {
constexpr double kMaxWorkspaceMapWork = 2.5e7;
int WorkspaceDof(const WorkspaceMapRequestMsg& r) { return r.laser_tracker_bi ? 3 : r.chain->chain.dof(); }
}  // namespace

Status Normalize(WorkspaceMapRequestMsg* r, const QueryContext&) {
  if (r->laser_tracker_bi) {
    if (!r->q) r->q = Eigen::Vector3d(r->laser_length, 0, 0);
  } else if (r->chain) {
    CAIRN_RETURN_IF_ERROR(ResolveArmPreset(&*r->chain));
    if (!r->q) r->q = Eigen::VectorXd::Zero(r->chain->chain.dof());
  }
  return Status();
}

Status Validate(const WorkspaceMapRequestMsg& r, const QueryContext&) {
  if (r.laser_tracker_bi) {
    const Eigen::Vector3d bi = *r.laser_tracker_bi;
    if (!bi.allFinite() || !(bi.norm() > 0)) return Error{"laser_tracker.b_i must be a finite non-zero vector"};
    if (!(r.laser_length > 0) || !std::isfinite(r.laser_length)) return Error{"laser_tracker.l must be positive"};
  } else if (r.chain) {
    CAIRN_RETURN_IF_ERROR(ValidateArmChain(*r.chain));
    for (int row : r.rows)
      if (row < 0 || row > 5) return Error{"rows must name twist rows 0..5 (vx vy vz wx wy wz)"};
    if (r.rows.empty()) return Error{"rows must not be empty"};
  } else {
    return Error{"give a \"chain\" or a \"laser_tracker\" model"};
  }
  const int dof = WorkspaceDof(r);
  if (r.q->size() != dof || !r.q->allFinite()) return Error{"q must have " + std::to_string(dof) + " finite entries"};
  if (r.joint_i < 0 || r.joint_i >= dof || r.joint_j < 0 || r.joint_j >= dof || r.joint_i == r.joint_j)
    return Error{"joints must be two different indices in 0.." + std::to_string(dof - 1)};
  if (r.cells_i < 2 || r.cells_j < 2 || r.cells_i > 2000 || r.cells_j > 2000) return Error{"cells must be 2..2000 per axis"};
  for (double v : {r.lo_i, r.hi_i, r.lo_j, r.hi_j})
    if (!std::isfinite(v)) return Error{"ranges must be finite"};
  if (!(r.lo_i < r.hi_i) || !(r.lo_j < r.hi_j)) return Error{"ranges must be [lo, hi] with lo < hi"};
  // Each cell evaluates a Jacobian of `rows` x dof and its SVD: 2000 x 2000 cells of rr1207 (7 dof,
  // 3 rows) took 9 s, so the bound below is about 3 s.
  const double work = double(r.cells_i) * r.cells_j * dof * (r.chain ? std::max<size_t>(r.rows.size(), 1) : 3);
  if (work > kMaxWorkspaceMapWork)
    return Error{"workspace_map work, cells x dof x rows = " + geometry::FullPrecision(work) + ", exceeds " +
                 geometry::FullPrecision(kMaxWorkspaceMapWork) + " (about 3 s); use fewer cells"};
  return Status();
}

WorkspaceMapReplyMsg Handle(const WorkspaceMapRequestMsg& r, const QueryContext&) {
  geometry::TaskJacobianFn J;
  if (r.laser_tracker_bi) {
    const Eigen::Vector3d b = r.laser_tracker_bi->normalized();
    J = [b](const Eigen::VectorXd& q) { return Eigen::MatrixXd(geometry::LaserTrackerJacobian(q, b)); };
  } else {
    J = geometry::ChainTaskJacobian(r.chain->chain, r.rows);
  }
  geometry::JointGridSpec spec;
  spec.joint_i = r.joint_i;
  spec.joint_j = r.joint_j;
  spec.lo_i = r.lo_i, spec.hi_i = r.hi_i, spec.lo_j = r.lo_j, spec.hi_j = r.hi_j;
  spec.cells_i = r.cells_i, spec.cells_j = r.cells_j;
  spec.measure = r.measure;
  WorkspaceMapReplyMsg out;
  out.id = r.id;
  out.map = geometry::ComputeJointGridMap(J, *r.q, spec);
  out.status = QueryStatus::kOk;
  out.message = std::to_string(spec.cells_i) + " x " + std::to_string(spec.cells_j) + " " +
                geometry::ToString(spec.measure) + " map over joints " + std::to_string(spec.joint_i) + ", " +
                std::to_string(spec.joint_j) + "; " + std::to_string(out.map.singular_cells.size()) +
                " cells on singular curves";
  return out;
}

// ---- arm_fk ----

Status Normalize(ArmFkRequestMsg* r, const QueryContext&) { return ResolveArmPreset(&r->chain); }

Status Validate(const ArmFkRequestMsg& r, const QueryContext&) {
  CAIRN_RETURN_IF_ERROR(ValidateArmChain(r.chain));
  return geometry::ValidateJointVector(r.chain.chain, r.q);
}

ArmFkReplyMsg Handle(const ArmFkRequestMsg& request, const QueryContext&) {
  ArmFkReplyMsg reply;
  reply.id = request.id;
  const geometry::SerialChain& chain = request.chain.chain;
  const auto X_0F = geometry::FramePoses(chain, request.q);
  reply.pose = X_0F.back().matrix();
  reply.position = X_0F.back().translation();
  const int n = static_cast<int>(chain.joints.size());
  reply.jacobian = geometry::JacobianFromFrames(chain, X_0F, n, 0);
  if (request.all_frames)
    for (size_t i = 1; i < X_0F.size(); ++i) reply.frames.push_back(X_0F[i].matrix());
  reply.status = QueryStatus::kOk;
  reply.message = "forward kinematics of " + std::to_string(n) + " joints";
  return reply;
}

// ---- arm_plan ----

namespace {
planning::ArmPlanOptions ArmPlanOptionsOf(const ArmPlanRequestMsg& r) {
  return {r.planner, r.time_limit, r.seed, r.simplify, r.clearance};  // ArmPlanOptions' member order
}

const std::vector<planning::BoxObstacle> kNoBoxes;

// The world of a validated request: its shapes, then the map (cairnd's live one, a copy of its
// .bt stream taken under the shared lock, or a file under the context's file policy).
Result<planning::ArmWorld> BuildArmPlanWorld(const ArmPlanRequestMsg& r, const QueryContext& context) {
  planning::ArmWorld world;
  AddArmObstacles({r.spheres, kNoBoxes, r.craters, r.moving_obstacles, r.moving_horizon}, &world);
  if (r.use_map && context.map) {
    const std::string bytes = context.map->Read([](const perception::WorldModel& m) { return m.BinaryBytes(); });
    if (Status e = world.AddOctreeBinary(bytes); !e.ok()) return Error{"use_map: " + e.message()};
  } else if (!r.map.empty()) {
    auto path = ResolveMapFile(context, r.map);
    if (!path) return Error{"map: " + path.message()};
    auto map = perception::WorldModel::Read(*path);
    if (!map) return Error{"map: " + map.message()};
    if (Status e = world.AddOctreeBinary(map->BinaryBytes()); !e.ok()) return Error{"map: " + e.message()};
  }
  return world;
}
}  // namespace

Status Normalize(ArmPlanRequestMsg* r, const QueryContext& context) {
  CAIRN_RETURN_IF_ERROR(ResolveArmPreset(&r->chain));
  if (r->use_tracks) AddTracks(context, r->track_radius, &r->moving_obstacles), r->use_tracks = false;
  return Status();
}

namespace {
// What the request's world needs: a valid chain, obstacles within the limits, and a map to read
// when it asks for one.
Status ValidateArmPlanWorld(const ArmPlanRequestMsg& r, const QueryContext& context) {
  CAIRN_RETURN_IF_ERROR(ValidateArmChain(r.chain));
  CAIRN_RETURN_IF_ERROR(CheckArmObstacles({r.spheres, kNoBoxes, r.craters, r.moving_obstacles, r.moving_horizon}));
  if (r.use_map && !context.map && r.map.empty())
    return Error{context.open_client_files ? "use_map without a live map needs \"map\": a .bt or .ot file (or use --server)"
                                           : "use_map: this cairnd keeps no world map (started with --no-map)"};
  return Status();
}
}  // namespace

Status Validate(const ArmPlanRequestMsg& r, const QueryContext& context) {
  CAIRN_RETURN_IF_ERROR(ValidateArmPlanWorld(r, context));
  return planning::CheckArmProblem(r.chain.chain, r.q_start, r.q_goal, ArmPlanOptionsOf(r));
}

Result<planning::ArmWorld> ArmPlanWorld(ArmPlanRequestMsg* request, const QueryContext& context) {
  CAIRN_RETURN_IF_ERROR(Normalize(request, context));
  CAIRN_RETURN_IF_ERROR(ValidateArmPlanWorld(*request, context));
  return BuildArmPlanWorld(*request, context);
}

ArmPlanReplyMsg Handle(const ArmPlanRequestMsg& r, const QueryContext& context) {
  using Reply = ArmPlanReplyMsg;
  auto world = BuildArmPlanWorld(r, context);
  if (!world) return Invalid<Reply>(r.id, world.message());
  // The deadline bounds OMPL's time too (time spent queued in cairnd counts).
  const auto deadline = Deadline(context, r.deadline_ms);
  if (deadline != std::chrono::steady_clock::time_point::max() && !(deadline > std::chrono::steady_clock::now())) {
    Reply out;
    out.id = r.id;
    out.status = QueryStatus::kTimeout;
    out.message = "the deadline passed before planning started";
    return out;
  }
  const planning::ArmPlanner* planner = planning::ArmPlanners().Find(r.planner);
  assert(planner && "the arm_plan handler takes a validated request (Answer<Q>)");
  const planning::ArmPlanResult result = planner->Solve(
      planning::MakeArmProblem(r.chain.chain, *world, r.q_start, r.q_goal, ArmPlanOptionsOf(r)), {r.time_limit, deadline});
  Reply out{{r.id, result.status, result.message}, Eigen::MatrixXd(), result.length, result.min_clearance,
            r.planner, result.planning_time, result.checked_states};  // ArmPlanReplyMsg's member order
  if (!result.waypoints.empty()) {
    out.waypoints.resize(static_cast<Eigen::Index>(result.waypoints.size()), r.chain.chain.dof());
    for (size_t i = 0; i < result.waypoints.size(); ++i) out.waypoints.row(static_cast<Eigen::Index>(i)) = result.waypoints[i].transpose();
  }
  return out;
}

// ---- one-shot answers ----

StateTransferReplyMsg HandleStateTransfer(const StateTransferRequestMsg& r) { return Answer<StateTransferQuery>(r, QueryContext{}); }
NullSpaceStepReplyMsg HandleNullSpaceStep(const NullSpaceStepRequestMsg& r) { return Answer<NullSpaceStepQuery>(r, QueryContext{}); }
SingularityReplyMsg HandleSingularity(const SingularityRequestMsg& r) { return Answer<SingularityQuery>(r, QueryContext{}); }
WorkspaceMapReplyMsg HandleWorkspaceMap(const WorkspaceMapRequestMsg& r) { return Answer<WorkspaceMapQuery>(r, QueryContext{}); }

}  // namespace cairn::services
