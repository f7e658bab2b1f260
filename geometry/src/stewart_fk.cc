// Forward kinematics of Stewart platforms: damped Newton from a guess; all assemblies of the
// octahedral 3-3 platform in closed form (Griffis & Duffy, ref. 14 of 1A/2) through the resultant
// of the three triangle-side equations in the half-angle tangents of the top vertices about the
// base edges; and a seeded multi-start for general 6-6 layouts.
#include <Eigen/Dense>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <unsupported/Eigen/Polynomials>

#include "cairn/geometry/stewart.h"

namespace cairn::geometry {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Complex = std::complex<double>;

PlatformPose FromVector(const Vec6& x) { return {x.head<3>(), x.tail<3>()}; }
Vec6 ToVector(const PlatformPose& p) {
  Vec6 x;
  x << p.p_BP, p.rpy;
  return x;
}

double PoseDistance(const PlatformPose& a, const PlatformPose& b) {
  const Eigen::Matrix3d dR = RotationFromRpy(a.rpy).transpose() * RotationFromRpy(b.rpy);
  const double angle = Eigen::AngleAxisd(dR).angle();
  return (a.p_BP - b.p_BP).norm() + angle;
}

// Wrap rpy into a canonical range so that duplicate assemblies compare equal.
PlatformPose Canonical(const PlatformPose& p) {
  return {p.p_BP, RpyFromRotation(RotationFromRpy(p.rpy))};
}

}  // namespace

std::optional<ForwardSolution> ForwardNewton(const StewartPlatform& platform, const LegVector& legs,
                                             const PlatformPose& initial, int max_iterations) {
  if (!legs.allFinite() || !ValidatePose(initial).ok()) return std::nullopt;
  Vec6 x = ToVector(initial);
  LegVector f = LegLengths(platform, FromVector(x)) - legs;
  double lambda = 1e-6;
  const double scale = std::max(1.0, legs.cwiseAbs().maxCoeff());
  for (int it = 0; it < max_iterations; ++it) {
    if (f.cwiseAbs().maxCoeff() < 1e-12 * scale) {
      return ForwardSolution{Canonical(FromVector(x)), f.cwiseAbs().maxCoeff(), it};
    }
    const Eigen::Matrix<double, 6, 6> J = LegLengthJacobianRpy(platform, FromVector(x));
    // Levenberg-Marquardt: Newton near a solution, gradient-like far from it or near singular
    // configurations, so the iteration never blows up.
    bool improved = false;
    for (int tries = 0; tries < 12 && !improved; ++tries) {
      const Eigen::Matrix<double, 6, 6> A =
          J.transpose() * J + lambda * Eigen::Matrix<double, 6, 6>::Identity();
      const Vec6 dx = A.ldlt().solve(-J.transpose() * f);
      const Vec6 x_new = x + dx;
      const LegVector f_new = LegLengths(platform, FromVector(x_new)) - legs;
      if (f_new.allFinite() && f_new.squaredNorm() < f.squaredNorm()) {
        x = x_new;
        f = f_new;
        lambda = std::max(lambda * 0.1, 1e-12);
        improved = true;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) break;
  }
  const double residual = f.cwiseAbs().maxCoeff();
  if (residual < 1e-9) return ForwardSolution{Canonical(FromVector(x)), residual, max_iterations};
  return std::nullopt;
}

namespace {

struct Octahedron {
  std::array<Eigen::Vector3d, 3> base, top_P;  // distinct base points, distinct plate points
  std::array<std::array<int, 2>, 3> top_legs;  // legs at each top vertex
  std::array<std::array<int, 2>, 3> top_bases; // base indices at each top vertex
};

std::optional<Octahedron> FindOctahedron(const StewartPlatform& p) {
  auto cluster = [](const std::array<Eigen::Vector3d, 6>& pts, std::array<int, 6>* id,
                    std::vector<Eigen::Vector3d>* unique) {
    for (int i = 0; i < 6; ++i) {
      (*id)[i] = -1;
      for (size_t u = 0; u < unique->size(); ++u)
        if ((pts[i] - (*unique)[u]).norm() < 1e-9) (*id)[i] = static_cast<int>(u);
      if ((*id)[i] < 0) {
        (*id)[i] = static_cast<int>(unique->size());
        unique->push_back(pts[i]);
      }
    }
  };
  std::array<int, 6> bid, tid;
  std::vector<Eigen::Vector3d> ub, ut;
  cluster(p.p_BBi, &bid, &ub);
  cluster(p.p_PPi, &tid, &ut);
  if (ub.size() != 3 || ut.size() != 3) return std::nullopt;
  Octahedron o;
  std::array<int, 3> count = {0, 0, 0}, base_count = {0, 0, 0};
  for (int i = 0; i < 6; ++i) {
    const int t = tid[i];
    if (count[t] >= 2) return std::nullopt;
    o.top_legs[t][count[t]] = i;
    o.top_bases[t][count[t]] = bid[i];
    ++count[t];
    ++base_count[bid[i]];
  }
  for (int k = 0; k < 3; ++k) {
    if (count[k] != 2 || base_count[k] != 2) return std::nullopt;
    if (o.top_bases[k][0] == o.top_bases[k][1]) return std::nullopt;
    o.base[k] = ub[k];
    o.top_P[k] = ut[k];
  }
  // The legs must form one 6-cycle: the three top vertices use three different base edges.
  auto edge = [&](int k) {
    return std::minmax(o.top_bases[k][0], o.top_bases[k][1]);
  };
  if (edge(0) == edge(1) || edge(1) == edge(2) || edge(0) == edge(2)) return std::nullopt;
  return o;
}

// Circle on which a top vertex can move: centre c, radius r, in-plane basis (u, v).
struct Circle {
  Eigen::Vector3d c, u, v;
  double r;
  Eigen::Vector3d At(double theta) const {
    return c + r * (std::cos(theta) * u + std::sin(theta) * v);
  }
};

// Biquadratic in the half-angle tangents: sum M(a, b) x_k^a x_m^b = 0 encodes
// |T_k(theta_k) - T_m(theta_m)|^2 = d^2 (multiplied through by (1 + x_k^2)(1 + x_m^2)).
Eigen::Matrix3d SideEquation(const Circle& ck, const Circle& cm, double d) {
  const Eigen::Vector3d dc = ck.c - cm.c;
  const double K = dc.squaredNorm() + ck.r * ck.r + cm.r * cm.r - d * d;
  const double A = 2 * ck.r * dc.dot(ck.u), B = 2 * ck.r * dc.dot(ck.v);
  const double C = -2 * cm.r * dc.dot(cm.u), D = -2 * cm.r * dc.dot(cm.v);
  const double rr = -2 * ck.r * cm.r;
  const double E = rr * ck.u.dot(cm.u), F = rr * ck.u.dot(cm.v);
  const double G = rr * ck.v.dot(cm.u), H = rr * ck.v.dot(cm.v);
  const Eigen::Vector3d one(1, 0, 1), cs(1, 0, -1), sn(0, 2, 0);
  return K * one * one.transpose() + A * cs * one.transpose() + B * sn * one.transpose() +
         C * one * cs.transpose() + D * one * sn.transpose() + E * cs * cs.transpose() +
         F * cs * sn.transpose() + G * sn * cs.transpose() + H * sn * sn.transpose();
}

using CPoly = std::vector<Complex>;  // coefficients, lowest power first
CPoly Mul(const CPoly& a, const CPoly& b) {
  CPoly out(a.size() + b.size() - 1, 0.0);
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) out[i + j] += a[i] * b[j];
  return out;
}
CPoly Sub(CPoly a, const CPoly& b) {
  if (a.size() < b.size()) a.resize(b.size(), 0.0);
  for (size_t i = 0; i < b.size(); ++i) a[i] -= b[i];
  return a;
}

// Resultant (Sylvester determinant) of polynomials p (degree m) and q (degree n).
Complex Resultant(const CPoly& p, const CPoly& q) {
  const int m = static_cast<int>(p.size()) - 1, n = static_cast<int>(q.size()) - 1;
  Eigen::MatrixXcd S = Eigen::MatrixXcd::Zero(m + n, m + n);
  for (int r = 0; r < n; ++r)
    for (int i = 0; i <= m; ++i) S(r, r + i) = p[m - i];
  for (int r = 0; r < m; ++r)
    for (int i = 0; i <= n; ++i) S(n + r, r + i) = q[n - i];
  return S.partialPivLu().determinant();
}

// Real roots of sum c_i x^i = 0 for a quadratic (or lower) with real coefficients.
std::vector<double> QuadraticRoots(double c0, double c1, double c2) {
  const double scale = std::max({std::abs(c0), std::abs(c1), std::abs(c2), 1e-300});
  if (std::abs(c2) < 1e-12 * scale) {
    if (std::abs(c1) < 1e-12 * scale) return {};
    return {-c0 / c1};
  }
  const double disc = c1 * c1 - 4 * c2 * c0;
  if (disc < -1e-9 * c1 * c1 - 1e-12 * scale * scale) return {};
  const double s = std::sqrt(std::max(0.0, disc));
  const double q = -0.5 * (c1 + (c1 >= 0 ? s : -s));
  std::vector<double> roots;
  if (q != 0) roots.push_back(q / c2), roots.push_back(c0 / q);
  else roots.push_back(0.0);
  return roots;
}

double Eval(const Eigen::Matrix3d& M, double xk, double xm) {
  const Eigen::Vector3d a(1, xk, xk * xk), b(1, xm, xm * xm);
  return a.dot(M * b);
}

std::vector<PlatformPose> OctahedronAssemblies(const StewartPlatform& p, const Octahedron& o,
                                               const LegVector& legs, double rotation_offset) {
  std::array<Circle, 3> circles;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d ba = o.base[o.top_bases[k][0]], bb = o.base[o.top_bases[k][1]];
    const double la = legs[o.top_legs[k][0]], lb = legs[o.top_legs[k][1]];
    const Eigen::Vector3d axis = bb - ba;
    const double D = axis.norm();
    const Eigen::Vector3d e = axis / D;
    const double s = (la * la - lb * lb + D * D) / (2 * D);
    const double r2 = la * la - s * s;
    if (r2 <= 0) return {};  // the two legs cannot meet: no assembly
    Eigen::Vector3d u = e.unitOrthogonal();
    const Eigen::Vector3d v0 = e.cross(u);
    // Rotating the angle origin keeps theta = pi (x = infinity) away from real solutions.
    u = std::cos(rotation_offset + k) * u + std::sin(rotation_offset + k) * v0;
    circles[k] = {ba + s * e, u, e.cross(u), std::sqrt(r2)};
  }
  const double d01 = (o.top_P[0] - o.top_P[1]).norm(), d12 = (o.top_P[1] - o.top_P[2]).norm(),
               d20 = (o.top_P[2] - o.top_P[0]).norm();
  const Eigen::Matrix3d M01 = SideEquation(circles[0], circles[1], d01);  // [x0^a][x1^b]
  const Eigen::Matrix3d M12 = SideEquation(circles[1], circles[2], d12);  // [x1^a][x2^b]
  const Eigen::Matrix3d M20 = SideEquation(circles[2], circles[0], d20);  // [x2^a][x0^b]

  // Final resultant in x1, sampled on the unit circle and recovered by inverse DFT.
  constexpr int kSamples = 32;
  std::vector<Complex> values(kSamples);
  for (int s = 0; s < kSamples; ++s) {
    const Complex z = std::polar(1.0, 2 * M_PI * s / kSamples);
    const Complex zpow[3] = {1.0, z, z * z};
    // E01 as quadratic in x0: alpha_a = sum_b M01(a, b) z^b.
    Complex alpha[3];
    for (int a = 0; a < 3; ++a) alpha[a] = M01(a, 0) + M01(a, 1) * z + M01(a, 2) * z * z;
    // E20 as quadratic in x0 with coefficients quadratic in x2: beta_a(x2) = sum_b M20(b, a) x2^b.
    CPoly beta[3];
    for (int a = 0; a < 3; ++a) beta[a] = {M20(0, a), M20(1, a), M20(2, a)};
    auto scaled = [](const CPoly& q, Complex c) {
      CPoly out = q;
      for (auto& v : out) v *= c;
      return out;
    };
    // Res_x0 = (a2 b0 - a0 b2)^2 - (a2 b1 - a1 b2)(a1 b0 - a0 b1), a polynomial in x2.
    const CPoly t1 = Sub(scaled(beta[0], alpha[2]), scaled(beta[2], alpha[0]));
    const CPoly t2 = Sub(scaled(beta[1], alpha[2]), scaled(beta[2], alpha[1]));
    const CPoly t3 = Sub(scaled(beta[0], alpha[1]), scaled(beta[1], alpha[0]));
    const CPoly r = Sub(Mul(t1, t1), Mul(t2, t3));
    // E12 as quadratic in x2: gamma_b = sum_a M12(a, b) z^a.
    CPoly gamma(3);
    for (int b = 0; b < 3; ++b) gamma[b] = M12(0, b) * zpow[0] + M12(1, b) * zpow[1] + M12(2, b) * zpow[2];
    values[s] = Resultant(r, gamma);
  }
  Eigen::VectorXd coeffs(17);
  for (int j = 0; j <= 16; ++j) {
    Complex c = 0;
    for (int s = 0; s < kSamples; ++s) c += values[s] * std::polar(1.0, -2 * M_PI * j * s / kSamples);
    coeffs[j] = (c / double(kSamples)).real();
  }
  const double cmax = coeffs.cwiseAbs().maxCoeff();
  int degree = 16;
  while (degree > 0 && std::abs(coeffs[degree]) < 1e-13 * cmax) --degree;
  if (degree == 0) return {};
  Eigen::PolynomialSolver<double, Eigen::Dynamic> solver;
  solver.compute(Eigen::VectorXd(coeffs.head(degree + 1)));
  std::vector<PlatformPose> poses;
  for (int k = 0; k < solver.roots().size(); ++k) {
    const Complex root = solver.roots()[k];
    if (std::abs(root.imag()) > 1e-5 * (1 + std::abs(root))) continue;
    const double x1 = root.real();
    // Back substitution: x0 from E01(x0, x1), x2 from E12(x1, x2); keep consistent pairs.
    const Eigen::Vector3d p1(1, x1, x1 * x1);
    const Eigen::Vector3d c0 = M01 * p1;                       // coefficients in x0
    const Eigen::Vector3d c2 = M12.transpose() * p1;           // coefficients in x2
    for (double x0 : QuadraticRoots(c0[0], c0[1], c0[2])) {
      for (double x2 : QuadraticRoots(c2[0], c2[1], c2[2])) {
        const double residual = Eval(M20, x2, x0);
        const double scale = M20.cwiseAbs().sum() * (1 + x0 * x0) * (1 + x2 * x2);
        if (std::abs(residual) > 1e-6 * scale) continue;
        const Eigen::Vector3d T[3] = {circles[0].At(2 * std::atan(x0)),
                                      circles[1].At(2 * std::atan(x1)),
                                      circles[2].At(2 * std::atan(x2))};
        // Pose from the three plate points (Kabsch).
        Eigen::Vector3d mean_P = Eigen::Vector3d::Zero(), mean_B = Eigen::Vector3d::Zero();
        for (int i = 0; i < 3; ++i) mean_P += o.top_P[i] / 3.0, mean_B += T[i] / 3.0;
        Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
        for (int i = 0; i < 3; ++i) H += (o.top_P[i] - mean_P) * (T[i] - mean_B).transpose();
        Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
        Eigen::Matrix3d Dg = Eigen::Matrix3d::Identity();
        Dg(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
        const Eigen::Matrix3d R = svd.matrixV() * Dg * svd.matrixU().transpose();
        poses.push_back({mean_B - R * mean_P, RpyFromRotation(R)});
      }
    }
  }
  (void)p;
  return poses;
}

void AddUnique(std::vector<ForwardSolution>* out, const ForwardSolution& s) {
  for (const auto& e : *out)
    if (PoseDistance(e.pose, s.pose) < 1e-6) return;
  out->push_back(s);
}

}  // namespace

// ---- Special 6-6 (Griffis & Duffy 1A/2, U.S. patent 5,179,525) --------------------------------
// Three base "vertices" B_a and three plate vertices T_k; every leg joins a vertex of one side to
// a point on an edge line of the other side's triangle. By Stewart's theorem a leg from B_a to
// P = (1 - l) T_k + l T_m satisfies (1 - l)|B_a T_k|^2 + l |B_a T_m|^2 = L^2 + l (1 - l)|T_k T_m|^2
// (and symmetrically for a plate vertex to a base edge point): six linear equations in the
// squared vertex-to-vertex distances. When they involve exactly six (base, plate) vertex pairs in
// the octahedral cycle, they fix those distances, i.e. the leg lengths of an equivalent
// octahedron, which the closed form above solves: the paper's "eighth degree polynomial".
namespace {

struct SpecialSixSix {
  std::array<Eigen::Vector3d, 3> base, top;  // vertex triangles
  // Per leg: which end is the vertex, its index, the edge (two vertex indices) and ratio.
  struct Leg {
    bool base_vertex;  // true: base vertex to plate edge point
    int vertex;
    int edge_a, edge_b;
    double ratio;      // point = (1 - ratio) * edge_a + ratio * edge_b
  };
  std::array<Leg, 6> legs;
  std::array<std::pair<int, int>, 6> pairs;  // (base vertex, plate vertex) unknowns
};

// Finds three points among `pts` such that every other point lies on a line through two of them
// (strictly between is not required); returns vertex indices and, per point, its edge and ratio.
bool TriangleWithEdgePoints(const std::array<Eigen::Vector3d, 6>& pts, std::array<int, 3>* vertex,
                            std::array<std::array<double, 3>, 6>* edge_of) {
  for (int a = 0; a < 6; ++a)
    for (int b = a + 1; b < 6; ++b)
      for (int c = b + 1; c < 6; ++c) {
        const Eigen::Vector3d A = pts[a], B = pts[b], C = pts[c];
        if ((B - A).cross(C - A).norm() < 1e-9) continue;
        const std::array<int, 3> v = {a, b, c};
        bool ok = true;
        for (int i = 0; i < 6 && ok; ++i) {
          if (i == a || i == b || i == c) {
            (*edge_of)[i] = {-1, -1, 0};
            continue;
          }
          bool found = false;
          for (int e = 0; e < 3 && !found; ++e) {
            const int p = v[e], q = v[(e + 1) % 3];
            const Eigen::Vector3d d = pts[q] - pts[p];
            const double t = (pts[i] - pts[p]).dot(d) / d.squaredNorm();
            if ((pts[p] + t * d - pts[i]).norm() < 1e-9 && std::abs(t) > 1e-9 &&
                std::abs(t - 1) > 1e-9) {
              (*edge_of)[i] = {double(e), double((e + 1) % 3), t};
              found = true;
            }
          }
          ok = found;
        }
        if (ok) {
          *vertex = v;
          return true;
        }
      }
  return false;
}

std::optional<SpecialSixSix> FindSpecialSixSix(const StewartPlatform& p) {
  std::array<int, 3> bv, tv;
  std::array<std::array<double, 3>, 6> be, te;
  if (!TriangleWithEdgePoints(p.p_BBi, &bv, &be) || !TriangleWithEdgePoints(p.p_PPi, &tv, &te))
    return std::nullopt;
  auto index_of = [](const std::array<int, 3>& v, int i) {
    for (int k = 0; k < 3; ++k)
      if (v[k] == i) return k;
    return -1;
  };
  SpecialSixSix s;
  for (int k = 0; k < 3; ++k) s.base[k] = p.p_BBi[bv[k]], s.top[k] = p.p_PPi[tv[k]];
  std::vector<std::pair<int, int>> unknowns;
  for (int i = 0; i < 6; ++i) {
    const int b = index_of(bv, i), t = index_of(tv, i);
    if ((b >= 0) == (t >= 0)) return std::nullopt;  // vertex-vertex or edge-edge leg
    SpecialSixSix::Leg leg;
    leg.base_vertex = b >= 0;
    leg.vertex = leg.base_vertex ? b : t;
    const auto& e = leg.base_vertex ? te[i] : be[i];
    leg.edge_a = static_cast<int>(e[0]);
    leg.edge_b = static_cast<int>(e[1]);
    leg.ratio = e[2];
    s.legs[i] = leg;
    for (int end : {leg.edge_a, leg.edge_b}) {
      const auto pair = leg.base_vertex ? std::make_pair(leg.vertex, end) : std::make_pair(end, leg.vertex);
      if (std::find(unknowns.begin(), unknowns.end(), pair) == unknowns.end()) unknowns.push_back(pair);
    }
  }
  if (unknowns.size() != 6) return std::nullopt;
  for (int k = 0; k < 6; ++k) s.pairs[k] = unknowns[k];
  // Octahedral cycle: every base and every plate vertex in exactly two pairs.
  std::array<int, 3> nb = {0, 0, 0}, nt = {0, 0, 0};
  for (const auto& [a, k] : s.pairs) ++nb[a], ++nt[k];
  for (int k = 0; k < 3; ++k)
    if (nb[k] != 2 || nt[k] != 2) return std::nullopt;
  return s;
}

// Equivalent octahedron leg lengths from the special 6-6 legs; nullopt if the linear system is
// singular or a squared distance comes out non-positive (no assembly).
std::optional<std::pair<StewartPlatform, LegVector>> EquivalentOctahedron(
    const StewartPlatform& p, const SpecialSixSix& s, const LegVector& legs) {
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> rhs;
  auto unknown = [&](int a, int k) {
    for (int u = 0; u < 6; ++u)
      if (s.pairs[u] == std::make_pair(a, k)) return u;
    return -1;
  };
  for (int i = 0; i < 6; ++i) {
    const auto& leg = s.legs[i];
    const double l = leg.ratio;
    const auto& other = leg.base_vertex ? s.top : s.base;
    const double edge2 = (other[leg.edge_a] - other[leg.edge_b]).squaredNorm();
    const int ua = leg.base_vertex ? unknown(leg.vertex, leg.edge_a) : unknown(leg.edge_a, leg.vertex);
    const int ub = leg.base_vertex ? unknown(leg.vertex, leg.edge_b) : unknown(leg.edge_b, leg.vertex);
    A(i, ua) += 1 - l;
    A(i, ub) += l;
    rhs[i] = legs[i] * legs[i] + l * (1 - l) * edge2;
  }
  Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(A);
  if (!lu.isInvertible()) return std::nullopt;
  const Eigen::Matrix<double, 6, 1> d2 = lu.solve(rhs);
  StewartPlatform octa = p;
  LegVector octa_legs;
  for (int u = 0; u < 6; ++u) {
    if (!(d2[u] > 0)) return std::nullopt;
    octa.p_BBi[u] = s.base[s.pairs[u].first];
    octa.p_PPi[u] = s.top[s.pairs[u].second];
    octa_legs[u] = std::sqrt(d2[u]);
  }
  return std::make_pair(octa, octa_legs);
}

}  // namespace

bool IsOctahedral(const StewartPlatform& platform) { return FindOctahedron(platform).has_value(); }
bool IsSpecialSixSix(const StewartPlatform& platform) {
  return FindSpecialSixSix(platform).has_value();
}

namespace {
void SortByDistance(std::vector<ForwardSolution>* out, const PlatformPose& reference) {
  std::sort(out->begin(), out->end(), [&](const ForwardSolution& a, const ForwardSolution& b) {
    return PoseDistance(a.pose, reference) < PoseDistance(b.pose, reference);
  });
}
}  // namespace

std::vector<ForwardSolution> ForwardMultiStart(const StewartPlatform& platform,
                                               const LegVector& legs,
                                               const PlatformPose& reference, int starts) {
  std::vector<ForwardSolution> out;
  if (!legs.allFinite() || (legs.array() <= 0).any()) return out;
  std::mt19937 rng(12345);
  double reach = legs.maxCoeff();
  for (int i = 0; i < 6; ++i) reach = std::max(reach, platform.p_BBi[i].norm());
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int s = 0; s < starts; ++s) {
    PlatformPose guess;
    guess.p_BP = {0.5 * reach * u(rng), 0.5 * reach * u(rng), reach * u(rng)};
    guess.rpy = {M_PI * u(rng), 0.5 * M_PI * u(rng), M_PI * u(rng)};
    if (s == 0) guess = reference;
    if (auto solution = ForwardNewton(platform, legs, guess, 60)) AddUnique(&out, *solution);
  }
  SortByDistance(&out, reference);
  return out;
}

std::vector<ForwardSolution> ForwardAll(const StewartPlatform& platform, const LegVector& legs,
                                        const PlatformPose& reference, int starts) {
  if (!legs.allFinite() || (legs.array() <= 0).any()) return {};
  std::vector<ForwardSolution> out;
  if (auto octahedron = FindOctahedron(platform)) {
    for (const PlatformPose& guess : OctahedronAssemblies(platform, *octahedron, legs, 0.3))
      if (auto polished = ForwardNewton(platform, legs, guess, 20)) AddUnique(&out, *polished);
  } else if (auto special = FindSpecialSixSix(platform)) {
    if (auto equivalent = EquivalentOctahedron(platform, *special, legs)) {
      const auto& [octa, octa_legs] = *equivalent;
      if (auto o = FindOctahedron(octa)) {
        for (const PlatformPose& guess : OctahedronAssemblies(octa, *o, octa_legs, 0.3))
          if (auto polished = ForwardNewton(platform, legs, guess, 20)) AddUnique(&out, *polished);
      }
    }
  } else {
    return ForwardMultiStart(platform, legs, reference, starts);
  }
  SortByDistance(&out, reference);
  return out;
}

}  // namespace cairn::geometry
