// The only translation unit that includes GiNaC.
#include "cairn/geometry/symbolic_singularity.h"

#include <ginac/ginac.h>

#include <cmath>
#include <set>
#include <sstream>

#include "cairn/geometry/singularity.h"

namespace cairn::geometry {
namespace {

using GiNaC::ex;
using GiNaC::symbol;

struct Context {
  std::map<std::string, symbol> symbols;
  std::vector<symbol> c, s;  // per joint (unused entries for prismatic joints)
  std::vector<std::optional<symbol>> d_var;
  std::vector<std::optional<symbol>> cos_var, sin_var;
  std::set<std::string> joint_symbol_names;

  symbol Get(const std::string& name) {
    auto it = symbols.find(name);
    if (it != symbols.end()) return it->second;
    return symbols.emplace(name, symbol(name)).first->second;
  }
};

/// Exact rational for doubles that are short decimals/fractions; the double otherwise.
ex Number(double v) {
  for (long den : {1L, 2L, 4L, 8L, 10L, 16L, 100L, 1000L, 10000L, 100000L, 1000000L}) {
    const double num = std::round(v * den);
    if (std::abs(num / den - v) <= 1e-12 * std::max(1.0, std::abs(v)) && std::abs(num) < 1e15)
      return GiNaC::numeric(static_cast<long>(num), den);
  }
  return GiNaC::numeric(v);
}

/// cos/sin of a fixed DH angle: exact for multiples of pi/2.
std::pair<ex, ex> CosSin(const std::string& text, Context& ctx) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end && *end == '\0' && !text.empty()) {
    const double k = v / (M_PI / 2);
    // |k| bounded before the cast: an angle such as 1e300 is a double, not a long (UB; found by
    // the query_idl fuzzer).
    if (std::abs(k) < 1e15 && std::abs(k - std::round(k)) < 1e-9) {
      static const int kCos[4] = {1, 0, -1, 0}, kSin[4] = {0, 1, 0, -1};
      const int i = ((static_cast<long>(std::round(k)) % 4) + 4) % 4;
      return {kCos[i], kSin[i]};
    }
    return {Number(std::cos(v)), Number(std::sin(v))};
  }
  const symbol a = ctx.Get(text);
  return {GiNaC::cos(a), GiNaC::sin(a)};
}

ex Scalar(const std::string& text, Context& ctx) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end && *end == '\0' && !text.empty()) return Number(v);
  return ctx.Get(text);
}

bool IsName(const std::string& t) {
  if (t.empty() || !(std::isalpha(static_cast<unsigned char>(t[0])) || t[0] == '_')) return false;
  for (char ch : t)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_') return false;
  return true;
}

// GiNaC orders terms by symbol hashes, which differ between calls; print canonically instead
// (terms and factors sorted as text) so equal expressions always give equal strings.
std::string Str(const ex& e) {
  if (GiNaC::is_a<GiNaC::add>(e)) {
    std::vector<std::string> terms;
    for (size_t i = 0; i < e.nops(); ++i) terms.push_back(Str(e.op(i)));
    std::sort(terms.begin(), terms.end());
    std::string out;
    for (const auto& t : terms) out += out.empty() || t[0] == '-' ? t : "+" + t;
    return out;
  }
  if (GiNaC::is_a<GiNaC::mul>(e)) {
    GiNaC::numeric coefficient = 1;
    std::vector<std::string> factors;
    for (size_t i = 0; i < e.nops(); ++i) {
      const ex f = e.op(i);
      if (GiNaC::is_a<GiNaC::numeric>(f)) {
        coefficient *= GiNaC::ex_to<GiNaC::numeric>(f);
        continue;
      }
      const std::string t = Str(f);
      factors.push_back(GiNaC::is_a<GiNaC::add>(f) ? "(" + t + ")" : t);
    }
    std::sort(factors.begin(), factors.end());
    std::string body;
    for (const auto& f : factors) body += (body.empty() ? "" : "*") + f;
    if (coefficient == 1) return body;
    if (coefficient == -1) return "-" + body;
    return Str(coefficient) + "*" + body;
  }
  if (GiNaC::is_a<GiNaC::power>(e)) {
    const ex base = e.op(0), exponent = e.op(1);
    std::string b = Str(base), x = Str(exponent);
    if (!GiNaC::is_a<GiNaC::symbol>(base) && !GiNaC::is_a<GiNaC::function>(base)) b = "(" + b + ")";
    if (!(GiNaC::is_a<GiNaC::numeric>(exponent) && GiNaC::ex_to<GiNaC::numeric>(exponent).is_pos_integer()))
      x = "(" + x + ")";
    return b + "^" + x;
  }
  std::ostringstream o;
  o << e;
  return o.str();
}

size_t Terms(const ex& e) { return GiNaC::is_a<GiNaC::add>(e) ? e.nops() : 1; }

/// Polynomial simplification with s_i^2 + c_i^2 = 1: the reduction with s_i^2 -> 1 - c_i^2 is
/// canonical (used for zero tests); the shorter of both reductions is what we print and factor.
struct Simplified {
  ex canonical, shortest;
};
Simplified Simplify(const ex& e, const Context& ctx) {
  GiNaC::lst to_c, to_s;
  for (size_t i = 0; i < ctx.cos_var.size(); ++i) {
    if (!ctx.cos_var[i]) continue;
    to_c.append(GiNaC::pow(*ctx.sin_var[i], 2) == 1 - GiNaC::pow(*ctx.cos_var[i], 2));
    to_s.append(GiNaC::pow(*ctx.cos_var[i], 2) == 1 - GiNaC::pow(*ctx.sin_var[i], 2));
  }
  ex base = GiNaC::expand(e);
  ex e1 = base, e2 = base;
  for (int pass = 0; pass < 8; ++pass) {  // algebraic subs reduces s^k one power of 2 at a time
    const ex n1 = GiNaC::expand(e1.subs(to_c, GiNaC::subs_options::algebraic));
    const ex n2 = GiNaC::expand(e2.subs(to_s, GiNaC::subs_options::algebraic));
    if (n1.is_equal(e1) && n2.is_equal(e2)) break;
    e1 = n1;
    e2 = n2;
  }
  ex best = base;
  if (Terms(e1) < Terms(best)) best = e1;
  if (Terms(e2) < Terms(best)) best = e2;
  return {e1, best};
}

bool HasJointSymbol(const ex& e, const Context& ctx) {
  for (const auto& name : ctx.joint_symbol_names)
    if (e.has(ctx.symbols.at(name))) return true;
  return false;
}

/// Whether factor f can vanish for some q within the limits (true when unsure).
bool CanVanish(const ex& f, const Context& ctx, const std::vector<SymbolicDhJoint>& joints,
               const std::vector<std::pair<double, double>>& limits) {
  if (!HasJointSymbol(f, ctx)) return false;  // a link parameter: assumed non-zero
  for (size_t i = 0; i < joints.size(); ++i) {
    const bool lim = i < limits.size();
    const double lo = lim ? limits[i].first : -INFINITY, hi = lim ? limits[i].second : INFINITY;
    char* end = nullptr;
    if (ctx.cos_var[i] && (f.is_equal(*ctx.cos_var[i]) || f.is_equal(*ctx.sin_var[i]))) {
      if (!lim) return true;
      const double off = std::strtod(joints[i].theta.c_str(), &end);
      if (!(end && *end == '\0')) return true;
      // Zeros of sin at k*pi, of cos at pi/2 + k*pi, in total angle theta + q.
      const double shift = f.is_equal(*ctx.sin_var[i]) ? 0.0 : M_PI / 2;
      const double k = std::ceil((lo + off - shift) / M_PI - 1e-12);
      return shift + k * M_PI <= hi + off + 1e-12;
    }
    if (ctx.d_var[i] && f.is_equal(*ctx.d_var[i])) {
      if (!lim) return true;
      const double off = std::strtod(joints[i].d.c_str(), &end);
      if (!(end && *end == '\0')) return true;
      return lo + off <= 0 && 0 <= hi + off;
    }
  }
  return true;
}

std::vector<ex> Factors(const ex& factored) {
  std::vector<ex> out;
  auto add = [&](ex f) {
    if (GiNaC::is_a<GiNaC::power>(f)) f = f.op(0);
    if (GiNaC::is_a<GiNaC::numeric>(f)) return;
    out.push_back(f);
  };
  if (GiNaC::is_a<GiNaC::mul>(factored)) {
    for (size_t i = 0; i < factored.nops(); ++i) add(factored.op(i));
  } else {
    add(factored);
  }
  return out;
}

}  // namespace

Result<SymbolicSingularity> AnalyzeSingularitySymbolic(
    const std::vector<SymbolicDhJoint>& joints, const std::vector<std::pair<double, double>>& limits,
    int point_frame, int expressed_frame) {
  const int n = static_cast<int>(joints.size());
  if (n < 1 || n > 6) {
    return Error{"symbolic singularity analysis needs 1..6 joints, got " + std::to_string(n)};
  }
  if (point_frame < 0 || point_frame > n || expressed_frame < 0 || expressed_frame > n) {
    return Error{"frame must be in 0.." + std::to_string(n)};
  }
  // Work budget: expressions swell with every named constant (a 6-joint chain with all a, d named
  // ran GiNaC out of stack). Joints plus named constants stay within kMaxSymbolicUnknowns, which
  // every example of 2B/1 and the Stanford arm (6 joints, d1 d2 d6) meet.
  std::set<std::string> names;
  for (const auto& j : joints) {
    const bool revolute = j.type == JointType::kRevolute;
    for (const std::string* t : {revolute ? &j.d : &j.theta, &j.a, &j.alpha})
      if (IsName(*t)) names.insert(*t);
  }
  if (n + static_cast<int>(names.size()) > kMaxSymbolicUnknowns) {
    return Error{"symbolic analysis of " + std::to_string(n) + " joints with " + std::to_string(names.size()) +
             " named constants exceeds the work limit (joints + named constants <= " +
             std::to_string(kMaxSymbolicUnknowns) + "); give some constants as numbers"};
  }
  Context ctx;
  ctx.d_var.resize(n);
  ctx.cos_var.resize(n);
  ctx.sin_var.resize(n);
  try {
    std::vector<GiNaC::matrix> X_0F;
    GiNaC::matrix X = GiNaC::ex_to<GiNaC::matrix>(GiNaC::unit_matrix(4));
    X_0F.push_back(X);
    for (int i = 0; i < n; ++i) {
      const auto& j = joints[i];
      for (const std::string* t : {&j.d, &j.theta, &j.a, &j.alpha}) {
        char* end = nullptr;
        std::strtod(t->c_str(), &end);
        if (!(end && *end == '\0' && !t->empty()) && !IsName(*t)) {
          return Error{"joint " + std::to_string(i) + ": '" + *t + "' is neither a number nor a name"};
        }
      }
      ex ct, st, d;
      const std::string idx = std::to_string(i + 1);
      if (j.type == JointType::kRevolute) {
        ctx.cos_var[i] = ctx.Get("c" + idx);
        ctx.sin_var[i] = ctx.Get("s" + idx);
        ctx.joint_symbol_names.insert("c" + idx);
        ctx.joint_symbol_names.insert("s" + idx);
        ct = *ctx.cos_var[i];
        st = *ctx.sin_var[i];
        d = Scalar(j.d, ctx);
      } else {
        std::tie(ct, st) = CosSin(j.theta, ctx);
        ctx.d_var[i] = ctx.Get("d" + idx);
        ctx.joint_symbol_names.insert("d" + idx);
        d = *ctx.d_var[i];
      }
      const auto [ca, sa] = CosSin(j.alpha, ctx);
      const ex a = Scalar(j.a, ctx);
      GiNaC::matrix T = {{ct, -st * ca, st * sa, a * ct},
                         {st, ct * ca, -ct * sa, a * st},
                         {0, sa, ca, d},
                         {0, 0, 0, 1}};
      X = X.mul(T);
      for (unsigned r = 0; r < 4; ++r)
        for (unsigned c = 0; c < 4; ++c) X(r, c) = GiNaC::expand(X(r, c));
      X_0F.push_back(X);
    }
    auto col = [](const GiNaC::matrix& M, unsigned c) {
      return GiNaC::matrix{{M(0, c)}, {M(1, c)}, {M(2, c)}};
    };
    auto cross = [](const GiNaC::matrix& u, const GiNaC::matrix& v) {
      return GiNaC::matrix{{u(1, 0) * v(2, 0) - u(2, 0) * v(1, 0)},
                           {u(2, 0) * v(0, 0) - u(0, 0) * v(2, 0)},
                           {u(0, 0) * v(1, 0) - u(1, 0) * v(0, 0)}};
    };
    const GiNaC::matrix p = col(X_0F[point_frame], 3);
    GiNaC::matrix R_k0(3, 3);
    for (unsigned r = 0; r < 3; ++r)
      for (unsigned c = 0; c < 3; ++c) R_k0(r, c) = X_0F[expressed_frame](c, r);
    GiNaC::matrix J(6, n);
    for (int i = 0; i < n; ++i) {
      const GiNaC::matrix z = col(X_0F[i], 2), o = col(X_0F[i], 3);
      GiNaC::matrix lin, ang;
      if (joints[i].type == JointType::kRevolute) {
        lin = R_k0.mul(cross(z, p.sub(o)));
        ang = R_k0.mul(z);
      } else {
        lin = R_k0.mul(z);
        ang = GiNaC::matrix(3, 1);
      }
      for (unsigned r = 0; r < 3; ++r) {
        J(r, i) = Simplify(lin(r, 0), ctx).shortest;
        J(r + 3, i) = Simplify(ang(r, 0), ctx).shortest;
      }
    }
    SymbolicSingularity out;
    out.jacobian.assign(6, std::vector<std::string>(n));
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < n; ++c) out.jacobian[r][c] = Str(J(r, c));

    // Minors, their vanishing factors, and the Binet-Cauchy sum.
    std::vector<ex> all_factors;  // distinct vanishing factors
    std::vector<std::vector<int>> minor_sets;
    bool never_singular = false;
    ex det_weighted = 0;
    for (const auto& rows : Combinations(6, n)) {
      GiNaC::matrix Jr(n, n);
      for (int r = 0; r < n; ++r)
        for (int c = 0; c < n; ++c) Jr(r, c) = J(rows[r], c);
      const Simplified det = Simplify(Jr.determinant(), ctx);
      SymbolicMinor m;
      m.rows = rows;
      m.identically_zero = det.canonical.is_zero();
      const ex factored = m.identically_zero ? ex(0) : GiNaC::factor(det.shortest);
      m.expr = Str(factored);
      if (!m.identically_zero) {
        ex weight = 1;
        for (int r : rows) weight *= ctx.Get("x" + std::to_string(r + 1));
        det_weighted += GiNaC::pow(factored, 2) * weight;
        std::vector<int> set;
        for (const ex& f : Factors(factored)) {
          if (!CanVanish(f, ctx, joints, limits)) continue;
          m.zero_factors.push_back(Str(f));
          size_t k = 0;
          while (k < all_factors.size() && !all_factors[k].is_equal(f)) ++k;
          if (k == all_factors.size()) all_factors.push_back(f);
          set.push_back(static_cast<int>(k));
        }
        if (set.empty()) never_singular = true;
        minor_sets.push_back(set);
      }
      out.minors.push_back(m);
    }
    out.det_weighted = Str(det_weighted);

    if (minor_sets.empty()) {
      out.surface = "all";
    } else if (never_singular) {
      out.surface = "none";
    } else {
      // Minimal sets of factors that vanish together and zero every minor (hitting sets),
      // excluding those that need s_i = c_i = 0.
      const int u = static_cast<int>(all_factors.size());
      std::vector<std::vector<int>> found;
      for (int size = 1; size <= std::min(u, 4); ++size) {
        for (const auto& H : Combinations(u, size)) {
          bool superset = false;
          for (const auto& f : found) {
            bool contained = true;
            for (int x : f) contained &= std::find(H.begin(), H.end(), x) != H.end();
            superset |= contained;
          }
          if (superset) continue;
          bool hits = true;
          for (const auto& set : minor_sets) {
            bool any = false;
            for (int x : set) any |= std::find(H.begin(), H.end(), x) != H.end();
            hits &= any;
          }
          if (!hits) continue;
          bool feasible = true;
          for (int i = 0; i < n; ++i) {
            if (!ctx.cos_var[i]) continue;
            bool has_c = false, has_s = false;
            for (int x : H) {
              has_c |= all_factors[x].is_equal(*ctx.cos_var[i]);
              has_s |= all_factors[x].is_equal(*ctx.sin_var[i]);
            }
            feasible &= !(has_c && has_s);
          }
          if (feasible) found.push_back(H);
        }
      }
      if (found.empty()) {
        out.surface = "none";
      } else {
        std::string s;
        for (const auto& H : found) {
          std::vector<std::string> names;
          for (int x : H) names.push_back(Str(all_factors[x]));
          std::sort(names.begin(), names.end());
          std::string sum;
          for (const auto& f : names) {
            const bool atom = f.find_first_of("+-*/") == std::string::npos;
            sum += (sum.empty() ? "" : "+") + (names.size() == 1 ? f : (atom ? f : "(" + f + ")") + "^2");
          }
          out.surface_sets.push_back(names);
          if (!s.empty()) s += " or ";
          s += sum + " = 0";
        }
        out.surface = s;
      }
    }
    return out;
  } catch (const std::exception& e) {
    return Error{std::string("symbolic computation failed: ") + e.what()};
  }
}

Result<double> EvaluateSymbolic(const std::string& expr, const std::map<std::string, double>& values) {
  try {
    GiNaC::symtab table;
    GiNaC::lst subs;
    for (const auto& [name, v] : values) {
      symbol s(name);
      table[name] = s;
      subs.append(s == GiNaC::numeric(v));
    }
    GiNaC::parser reader(table, true);
    const ex e = GiNaC::evalf(reader(expr).subs(subs));
    if (!GiNaC::is_a<GiNaC::numeric>(e)) {
      return Error{"expression has free symbols after substitution: " + Str(e)};
    }
    return GiNaC::ex_to<GiNaC::numeric>(e).to_double();
  } catch (const std::exception& e) {
    return Error{e.what()};
  }
}

}  // namespace cairn::geometry
