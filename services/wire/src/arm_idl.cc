// IDL <-> message conversions for the arm queries.
#include <sstream>

#include "cairn/services/detail/idl_conversions.h"
#include "cairn/geometry/polygon.h"

namespace cairn::services::detail {
namespace {

proto::DenseMatrix M(const Eigen::MatrixXd& m) {
  proto::DenseMatrix out;
  out.rows(static_cast<int32_t>(m.rows()));
  out.cols(static_cast<int32_t>(m.cols()));
  std::vector<double> data;
  data.reserve(m.size());
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) data.push_back(m(r, c));
  out.data(std::move(data));
  return out;
}
// A matrix whose data does not match rows x cols comes back empty (the handler rejects it).
Eigen::MatrixXd E(const proto::DenseMatrix& m) {
  if (m.rows() <= 0 || m.cols() <= 0 || m.data().size() != static_cast<size_t>(m.rows()) * m.cols())
    return Eigen::MatrixXd();
  Eigen::MatrixXd out(m.rows(), m.cols());
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) out(r, c) = m.data()[static_cast<size_t>(r) * m.cols() + c];
  return out;
}
std::vector<double> V(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }
Eigen::VectorXd V(const std::vector<double>& v) {
  return v.empty() ? Eigen::VectorXd() : Eigen::Map<const Eigen::VectorXd>(v.data(), v.size());
}

bool IsNumber(const std::string& s, double* v) {
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return !s.empty() && end && *end == '\0';
}

}  // namespace

proto::ArmChain ToIdl(const ArmChainMsg& m) {
  proto::ArmChain c;
  c.preset(m.preset);
  if (!m.preset.empty()) return c;
  for (size_t i = 0; i < m.chain.joints.size(); ++i) {
    const auto& j = m.chain.joints[i];
    proto::DhJoint d;
    d.prismatic(j.type == geometry::JointType::kPrismatic);
    d.d(j.d);
    d.theta(j.theta);
    d.a(j.a);
    d.alpha(j.alpha);
    if (i < m.text.size()) {
      double v;
      const auto& t = m.text[i];
      if (!IsNumber(t.d, &v)) d.d_name(t.d);
      if (!IsNumber(t.theta, &v)) d.theta_name(t.theta);
      if (!IsNumber(t.a, &v)) d.a_name(t.a);
      if (!IsNumber(t.alpha, &v)) d.alpha_name(t.alpha);
    }
    c.dh().push_back(d);
  }
  for (const auto& [lo, hi] : m.chain.limits) {
    c.limit_lo().push_back(lo);
    c.limit_hi().push_back(hi);
  }
  for (const auto& cap : m.chain.capsules) c.capsule_radius().push_back(cap.radius);
  return c;
}

ArmChainMsg FromIdl(const proto::ArmChain& c) {
  ArmChainMsg m;
  m.preset = c.preset();
  if (!m.preset.empty()) return m;
  for (const auto& d : c.dh()) {
    const auto type = d.prismatic() ? geometry::JointType::kPrismatic : geometry::JointType::kRevolute;
    m.chain.joints.push_back({type, d.d(), d.theta(), d.a(), d.alpha()});
    geometry::SymbolicDhJoint t{type, geometry::FullPrecision(d.d()), geometry::FullPrecision(d.theta()), geometry::FullPrecision(d.a()), geometry::FullPrecision(d.alpha())};
    if (!d.d_name().empty()) t.d = d.d_name(), m.has_names = true;
    if (!d.theta_name().empty()) t.theta = d.theta_name(), m.has_names = true;
    if (!d.a_name().empty()) t.a = d.a_name(), m.has_names = true;
    if (!d.alpha_name().empty()) t.alpha = d.alpha_name(), m.has_names = true;
    m.text.push_back(t);
  }
  // Mismatched limit sequences surface as a chain validation error (sizes differ).
  for (size_t i = 0; i < std::max(c.limit_lo().size(), c.limit_hi().size()); ++i)
    m.chain.limits.push_back({i < c.limit_lo().size() ? c.limit_lo()[i] : NAN,
                              i < c.limit_hi().size() ? c.limit_hi()[i] : NAN});
  for (double r : c.capsule_radius()) m.chain.capsules.push_back({r});
  return m;
}

proto::DenseMatrix ToIdl(const Eigen::MatrixXd& m) { return M(m); }
Eigen::MatrixXd FromIdl(const proto::DenseMatrix& m) { return E(m); }

proto::BoxIdl ToIdl(const planning::BoxObstacle& b) {
  proto::BoxIdl p;
  p.center(ToIdl(Eigen::Vector3d(b.X_0B.translation())));
  p.size(ToIdl(b.size));
  return p;
}
planning::BoxObstacle FromIdl(const proto::BoxIdl& b) {
  planning::BoxObstacle x;
  x.X_0B.translation() = FromIdl(b.center());
  x.size = FromIdl(b.size());
  return x;
}

proto::Polygon2 ToIdl(const std::vector<Eigen::Vector2d>& polygon) {
  proto::Polygon2 out;
  for (const auto& p : polygon) {
    proto::Point2 q;
    q.x(p.x());
    q.y(p.y());
    out.vertices().push_back(q);
  }
  return out;
}
std::vector<Eigen::Vector2d> FromIdl(const proto::Polygon2& polygon) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : polygon.vertices()) out.emplace_back(p.x(), p.y());
  return out;
}

std::string ToIdl(planning::TaskKind task) { return task == planning::TaskKind::kPose ? "pose" : "position"; }
planning::TaskKind FromIdl(const std::string& task) {
  return task == "pose" ? planning::TaskKind::kPose : planning::TaskKind::kPosition;
}

proto::SingularityReply ToIdl(const SingularityReplyMsg& m) {
  proto::SingularityReply r;
  ReplyHeaderToIdl(m, &r);
  r.numeric(m.numeric);
  r.rank(m.rank);
  r.singular(m.singular);
  r.det_weighted(m.det_weighted);
  for (const auto& x : m.minors) {
    proto::SingularityMinor s;
    for (int row : x.rows) s.rows().push_back(geometry::TwistRowName(row));
    s.det(x.det);
    s.singular(x.singular);
    s.expr(x.expr);
    r.minors().push_back(s);
  }
  r.jacobian(M(m.jacobian));
  for (const auto& row : m.jacobian_expr)
    for (const auto& e : row) r.jacobian_expr().push_back(e);
  r.det_weighted_expr(m.det_weighted_expr);
  r.surface(m.surface);
  return r;
}
SingularityReplyMsg FromIdl(const proto::SingularityReply& r) {
  SingularityReplyMsg m;
  ReplyHeaderFromIdl(r, &m);
  m.numeric = r.numeric();
  m.rank = r.rank();
  m.singular = r.singular();
  m.det_weighted = r.det_weighted();
  for (const auto& s : r.minors()) {
    SingularityMinorMsg x;
    for (const auto& name : s.rows())
      for (int k = 0; k < 6; ++k)
        if (name == geometry::TwistRowName(k)) x.rows.push_back(k);
    x.det = s.det();
    x.singular = s.singular();
    x.expr = s.expr();
    m.minors.push_back(x);
  }
  m.jacobian = E(r.jacobian());
  const size_t n = r.jacobian_expr().size() / 6;
  for (size_t row = 0; row < 6 && n > 0; ++row)
    m.jacobian_expr.emplace_back(r.jacobian_expr().begin() + row * n, r.jacobian_expr().begin() + (row + 1) * n);
  m.det_weighted_expr = r.det_weighted_expr();
  m.surface = r.surface();
  return m;
}

proto::WorkspaceMapRequest ToIdl(const WorkspaceMapRequestMsg& m) {
  proto::WorkspaceMapRequest r;
  r.id(m.id);
  r.laser_tracker(m.laser_tracker_bi.has_value());
  if (m.laser_tracker_bi) r.b_i(ToIdl(*m.laser_tracker_bi));
  r.l(m.laser_length);
  if (m.chain) r.chain(ToIdl(*m.chain));
  r.joint_i(m.joint_i);
  r.joint_j(m.joint_j);
  r.lo_i(m.lo_i);
  r.hi_i(m.hi_i);
  r.lo_j(m.lo_j);
  r.hi_j(m.hi_j);
  r.cells_i(m.cells_i);
  r.cells_j(m.cells_j);
  if (m.q) r.q(V(*m.q));
  r.measure(geometry::ToString(m.measure));
  for (int row : m.rows) r.rows().push_back(row);
  return r;
}
WorkspaceMapRequestMsg FromIdl(const proto::WorkspaceMapRequest& r) {
  WorkspaceMapRequestMsg m;
  m.id = r.id();
  if (r.laser_tracker()) m.laser_tracker_bi = FromIdl(r.b_i());
  else m.chain = FromIdl(r.chain());
  m.laser_length = r.l();
  m.joint_i = r.joint_i();
  m.joint_j = r.joint_j();
  m.lo_i = r.lo_i(), m.hi_i = r.hi_i(), m.lo_j = r.lo_j(), m.hi_j = r.hi_j();
  m.cells_i = r.cells_i();
  m.cells_j = r.cells_j();
  if (!r.q().empty()) m.q = V(r.q());
  m.measure = geometry::ParseDexterityMeasure(r.measure()).value_or(geometry::DexterityMeasure::kConditionNumber);
  m.rows.assign(r.rows().begin(), r.rows().end());
  return m;
}
proto::WorkspaceMapReply ToIdl(const WorkspaceMapReplyMsg& m) {
  proto::WorkspaceMapReply r;
  ReplyHeaderToIdl(m, &r);
  const auto& s = m.map.spec;
  r.measure(geometry::ToString(s.measure));
  r.joint_i(s.joint_i);
  r.joint_j(s.joint_j);
  r.lo_i(s.lo_i), r.hi_i(s.hi_i), r.lo_j(s.lo_j), r.hi_j(s.hi_j);
  r.values(M(m.map.value));
  for (auto [a, b] : m.map.singular_cells) {
    r.singular_i().push_back(a);
    r.singular_j().push_back(b);
  }
  return r;
}
WorkspaceMapReplyMsg FromIdl(const proto::WorkspaceMapReply& r) {
  WorkspaceMapReplyMsg m;
  ReplyHeaderFromIdl(r, &m);
  auto& s = m.map.spec;
  s.measure = geometry::ParseDexterityMeasure(r.measure()).value_or(geometry::DexterityMeasure::kConditionNumber);
  s.joint_i = r.joint_i();
  s.joint_j = r.joint_j();
  s.lo_i = r.lo_i(), s.hi_i = r.hi_i(), s.lo_j = r.lo_j(), s.hi_j = r.hi_j();
  m.map.value = E(r.values());
  s.cells_i = static_cast<int>(m.map.value.cols());
  s.cells_j = static_cast<int>(m.map.value.rows());
  for (size_t k = 0; k < std::min(r.singular_i().size(), r.singular_j().size()); ++k)
    m.map.singular_cells.push_back({r.singular_i()[k], r.singular_j()[k]});
  return m;
}

}  // namespace cairn::services::detail
