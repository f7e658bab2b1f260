#include "cairn/perception/walsh_stereo.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <thread>

namespace cairn::perception {
namespace {

// Cloned for AVX2 with run-time dispatch (GCC target_clones): twice the vector width for the
// two separable passes. AVX2 only, no FMA, so both clones round exactly alike.
// `mid` and `out` are caller-owned buffers reused from pair to pair (fresh megabyte vectors come
// from mmap as zeroed pages each time, which cost a quarter of the matcher's run time).
__attribute__((target_clones("avx2", "default"))) void Gaussian(const GrayImage& in, double sigma,
                                                                 std::vector<float>* mid_buffer,
                                                                 std::vector<float>* out_buffer) {
  const int r = std::max(1, static_cast<int>(std::ceil(3 * sigma)));
  std::vector<float> k(2 * r + 1);
  float sum = 0;
  for (int i = -r; i <= r; ++i) sum += k[i + r] = std::exp(-0.5f * i * i / float(sigma * sigma));
  for (float& v : k) v /= sum;
  const int W = in.width, H = in.height;
  mid_buffer->resize(in.data.size());
  out_buffer->resize(in.data.size());
  const float* src = in.data.data();
  float* mid = mid_buffer->data();
  for (int y = 0; y < H; ++y) {  // horizontal pass; clamped only near the borders
    const float* row = src + static_cast<size_t>(y) * W;
    float* dst = mid + static_cast<size_t>(y) * W;
    const int lo = std::min(r, W), hi = std::max(lo, W - r);  // interior: x in [lo, hi)
    for (int x = 0; x < lo; ++x) {
      float acc = 0;
      for (int i = -r; i <= r; ++i) acc += k[i + r] * row[std::clamp(x + i, 0, W - 1)];
      dst[x] = acc;
    }
    for (int x = hi; x < W; ++x) {
      float acc = 0;
      for (int i = -r; i <= r; ++i) acc += k[i + r] * row[std::clamp(x + i, 0, W - 1)];
      dst[x] = acc;
    }
    // Interior with the taps outside and x inside, so the compiler vectorises over x; the sums
    // are accumulated in the same order as above, so the result is bit-for-bit the same.
    std::fill(dst + lo, dst + hi, 0.0f);
    for (int i = -r; i <= r; ++i) {
      const float w = k[i + r];
      const float* s = row + i;
      for (int x = lo; x < hi; ++x) dst[x] += w * s[x];
    }
  }
  float* dst = out_buffer->data();
  for (int y = 0; y < H; ++y) {  // vertical pass, row by row for cache locality
    float* o = dst + static_cast<size_t>(y) * W;
    std::fill(o, o + W, 0.0f);
    for (int i = -r; i <= r; ++i) {
      const float* m = mid + static_cast<size_t>(std::clamp(y + i, 0, H - 1)) * W;
      const float w = k[i + r];
      for (int x = 0; x < W; ++x) o[x] += w * m[x];
    }
  }
}

struct Feature {
  int xi;       // window start; the feature sits at xi + n/2
  float a1;     // first coefficient (strength)
  std::array<float, 16> a;  // all n coefficients
  bool used = false;
};

// In-place fast Walsh-Hadamard transform of N samples (natural order). N is a template parameter
// so the butterflies unroll: the transform runs once per feature, tens of thousands per pair.
template <int N>
void Fwht(std::array<float, 16>& h) {
#pragma GCC unroll 4
  for (int len = 1; len < N; len <<= 1)
#pragma GCC unroll 8
    for (int i = 0; i < N; i += 2 * len)
#pragma GCC unroll 8
      for (int j = i; j < i + len; ++j) {
        const float a = h[j], b = h[j + len];
        h[j] = a + b;
        h[j + len] = a - b;
      }
}

// a1 (++++----) and a2 (++----++) of every window start from the row's prefix sums S, in the same
// arithmetic as a direct evaluation (so results do not depend on the clone that runs).
__attribute__((target_clones("avx2", "default"))) void FirstCoefficients(const double* S, int m, int n, double* a1,
                                                                          double* a2) {
  const int q = n / 4, h = n / 2, t = 3 * n / 4;
  for (int xi = 0; xi < m; ++xi) {
    a1[xi] = (S[xi + h] - S[xi]) - (S[xi + n] - S[xi + h]);
    a2[xi] = ((S[xi + q] - S[xi]) - (S[xi + t] - S[xi + q])) + (S[xi + n] - S[xi + t]);
  }
}

// Features of one row: |a1| peaks where a2 crosses zero (2D/2 §6.1). a1 and a2 come from prefix
// sums in O(1) per position; the full coefficient vector only at features (fast transform).
struct RowScratch {
  std::vector<double> prefix, a1, a2;
  std::vector<uint8_t> is_feature;
};

// 2D/2 §6.1 at every interior position: |a1| at least the threshold, a peak (>= the left
// neighbour, > the right one) and a zero crossing of a2 between the neighbours.
__attribute__((target_clones("avx2", "default"))) void FeatureMask(const double* a1, const double* a2, int m,
                                                                    double threshold, uint8_t* out) {
  out[0] = 0;
  if (m > 1) out[m - 1] = 0;
  for (int xi = 1; xi + 1 < m; ++xi) {
    const double v = std::abs(a1[xi]);
    // int, not bool, operands: `&` keeps the test free of branches (&& would short-circuit).
    const int peak = int(v >= threshold) & int(v >= std::abs(a1[xi - 1])) & int(v > std::abs(a1[xi + 1]));
    out[xi] = static_cast<uint8_t>(peak & int(!(a2[xi - 1] * a2[xi + 1] > 0)));
  }
}

template <int N>
void RowFeatures(const float* row, int W, const WalshStereoOptions& o, RowScratch* scratch, std::vector<Feature>* features) {
  const int n = N;
  auto& S = scratch->prefix;
  S.resize(W + 1);
  S[0] = 0.0;
  for (int x = 0; x < W; ++x) S[x + 1] = S[x] + row[x];
  const int m = W - n + 1;
  auto& a1 = scratch->a1;
  auto& a2 = scratch->a2;
  a1.resize(m);
  a2.resize(m);
  FirstCoefficients(S.data(), m, n, a1.data(), a2.data());
  std::vector<Feature>& out = *features;
  out.clear();
  const double threshold = o.feature_threshold * n;
  int bits = 0;
  while ((1 << bits) < n) ++bits;
  std::array<int, 16> sequency_to_natural{};
  for (int i = 0; i < n; ++i) {
    const int g = i ^ (i >> 1);
    int r = 0;
    for (int b = 0; b < bits; ++b)
      if (g & (1 << b)) r |= 1 << (bits - 1 - b);
    sequency_to_natural[i] = r;
  }
  // The feature test of every position first, branch-free so that it vectorises (most positions
  // fail it, and as branches they were mispredicted); then the transform at the survivors.
  auto& is_feature = scratch->is_feature;
  is_feature.resize(m);
  FeatureMask(a1.data(), a2.data(), m, threshold, is_feature.data());
  for (int xi = 1; xi + 1 < m; ++xi) {
    if (!is_feature[xi]) continue;
    // Fast Walsh-Hadamard transform of the window, read out in sequency order (= SequencyWalsh).
    std::array<float, 16> h{};
    for (int j = 0; j < n; ++j) h[j] = row[xi + j];
    Fwht<N>(h);
    Feature f{xi, static_cast<float>(a1[xi]), {}, false};
    for (int i = 0; i < n; ++i) f.a[i] = h[sequency_to_natural[i]];
    out.push_back(f);
  }
}

template <int N>
float Psi(const Feature& a, const Feature& b) {
  float s = 0;
#pragma GCC unroll 16
  for (int i = 0; i < N; ++i) s += std::abs(a.a[i] - b.a[i]);
  return s;
}

}  // namespace

int WalshKernel(int n, int i, int j) {
  // Sequency order: row i of the Hadamard matrix in bit-reversed Gray-code order.
  int bits = 0;
  while ((1 << bits) < n) ++bits;
  const int g = i ^ (i >> 1);  // Gray code of i
  int h = 0;                   // bit reversal of g
  for (int b = 0; b < bits; ++b)
    if (g & (1 << b)) h |= 1 << (bits - 1 - b);
  return __builtin_popcount(static_cast<unsigned>(h & j)) % 2 ? -1 : 1;
}

std::vector<double> SequencyWalsh(const std::vector<double>& x) {
  const int n = static_cast<int>(x.size());
  std::vector<double> h = x;
  for (int len = 1; len < n; len <<= 1)  // fast Walsh-Hadamard transform (natural order)
    for (int i = 0; i < n; i += 2 * len)
      for (int j = i; j < i + len; ++j) {
        const double a = h[j], b = h[j + len];
        h[j] = a + b;
        h[j + len] = a - b;
      }
  int bits = 0;
  while ((1 << bits) < n) ++bits;
  std::vector<double> out(n);
  for (int i = 0; i < n; ++i) {
    const int g = i ^ (i >> 1);
    int r = 0;
    for (int b = 0; b < bits; ++b)
      if (g & (1 << b)) r |= 1 << (bits - 1 - b);
    out[i] = h[r];
  }
  return out;
}

Status ValidateStereo(const GrayImage& l, const GrayImage& r, const WalshStereoOptions& o) {
  if (l.width <= 0 || l.height <= 0 || l.data.size() != static_cast<size_t>(l.width) * l.height)
    return Error{"left image is empty or malformed"};
  if (l.width != r.width || l.height != r.height || r.data.size() != l.data.size())
    return Error{"left and right images differ in size (" + std::to_string(l.width) + "x" + std::to_string(l.height) +
           " vs " + std::to_string(r.width) + "x" + std::to_string(r.height) + ")"};
  if (o.window != 4 && o.window != 8 && o.window != 16) return Error{"window must be 4, 8 or 16"};
  if (l.width < 2 * o.window) return Error{"images are narrower than two windows"};
  if (!(o.sigma >= 0 && o.sigma <= 20)) return Error{"sigma must be in [0, 20]"};
  if (o.max_disparity < 1 || o.max_disparity >= l.width) return Error{"max_disparity must be in 1..width-1"};
  if (o.threads != 1 && o.threads != 2) return Error{"threads must be 1 or 2"};
  if (!(o.epsilon >= 0) || !(o.feature_threshold >= 0)) return Error{"epsilon and feature_threshold must be >= 0"};
  for (float v : l.data)
    if (!std::isfinite(v)) return Error{"left image has non-finite pixels"};
  for (float v : r.data)
    if (!std::isfinite(v)) return Error{"right image has non-finite pixels"};
  return Status();
}

namespace {

// The matcher for window N (a template so the per-feature transform and psi unroll).
template <int N>
StereoResult Match(const GrayImage& left_in, const GrayImage& right_in, const WalshStereoOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  // Buffers kept per thread from one pair to the next (see Gaussian).
  thread_local std::vector<float> mid, smooth_left, smooth_right;
  thread_local RowScratch row_scratch;
  thread_local std::vector<Feature> fl, fr;
  thread_local std::vector<std::pair<float, int>> strength;
  thread_local std::vector<int> order, cache;
  thread_local std::vector<std::pair<int, int>> accepted, by_xi;
  const float* left = left_in.data.data();
  const float* right = right_in.data.data();
  if (o.sigma > 0) {
    Gaussian(left_in, o.sigma, &mid, &smooth_left);
    Gaussian(right_in, o.sigma, &mid, &smooth_right);
    left = smooth_left.data();
    right = smooth_right.data();
  }
  const int W = left_in.width;
  StereoResult res;
  res.disparity.width = W;
  res.disparity.height = left_in.height;
  res.disparity.data.assign(left_in.data.size(), 0.0f);
  const int half = N / 2;
  // Rows are matched independently (2D/2 works on row pairs): with two threads each takes half of
  // them, with its own scratch (thread_local) and counts; the disparity rows do not overlap.
  auto rows = [&](int y_begin, int y_end, StereoStats* stats) {
    for (int y = y_begin; y < y_end; ++y) {
      RowFeatures<N>(left + static_cast<size_t>(y) * W, W, o, &row_scratch, &fl);
      RowFeatures<N>(right + static_cast<size_t>(y) * W, W, o, &row_scratch, &fr);
      stats->features_left += static_cast<int>(fl.size());
      stats->features_right += static_cast<int>(fr.size());
      // Step 1: the reference row has fewer features.
      const bool left_ref = fl.size() <= fr.size();
      auto& ref = left_ref ? fl : fr;
      auto& other = left_ref ? fr : fl;
      // Strongest first. The keys are sorted beside their indices (contiguous, not looked up in the
      // 76-byte features); std::sort makes the same moves for the same comparisons, so the order,
      // ties included, is the one sorting the indices by |a1| gave.
      strength.resize(ref.size());
      for (size_t i = 0; i < ref.size(); ++i) strength[i] = {std::abs(ref[i].a1), static_cast<int>(i)};
      std::sort(strength.begin(), strength.end(),
                [](const std::pair<float, int>& a, const std::pair<float, int>& b) { return a.first > b.first; });
      order.resize(ref.size());
      for (size_t i = 0; i < ref.size(); ++i) order[i] = strength[i].second;
      // Best unused partner in the other row within the disparity range (step 3, eqs. 13-15).
      // `other` is in increasing xi: only the disparity window is scanned.
      auto best = [&](const Feature& f) {
        int arg = -1;
        float min_psi = INFINITY;
        const int lo_xi = left_ref ? f.xi - o.max_disparity : f.xi;
        const int hi_xi = left_ref ? f.xi : f.xi + o.max_disparity;
        auto first = std::lower_bound(other.begin(), other.end(), lo_xi,
                                      [](const Feature& a, int v) { return a.xi < v; });
        for (size_t j = static_cast<size_t>(first - other.begin()); j < other.size() && other[j].xi <= hi_xi; ++j) {
          if (other[j].used) continue;
          const int d = left_ref ? f.xi - other[j].xi : other[j].xi - f.xi;  // x_left - x_right
          if (d < 0 || d > o.max_disparity) continue;
          const float p = Psi<N>(f, other[j]);
          if (p < min_psi) min_psi = p, arg = static_cast<int>(j);
        }
        return arg;
      };
      // The candidate set only shrinks (matched features are removed), so a cached best partner
      // stays the best until it is itself taken.
      cache.assign(ref.size(), -2);
      auto best_of = [&](int i) {
        if (cache[i] == -2 || (cache[i] >= 0 && other[cache[i]].used)) cache[i] = best(ref[i]);
        return cache[i];
      };
      // Step 2: the two strongest remaining features; step 4: consistency of their spacing.
      int last_ref = -1, last_other = -1;  // the previous accepted pair stands in for max2 at the end
      accepted.clear();  // (ref index, other index)
      for (size_t k = 0; k < order.size(); ++k) {
        Feature& m1 = ref[order[k]];
        const int p1 = best_of(order[k]);
        if (p1 < 0) continue;
        int q_ref = -1, q_other = -1;
        for (size_t k2 = k + 1; k2 < order.size() && q_ref < 0; ++k2) {
          const int cand = best_of(order[k2]);
          if (cand >= 0 && cand != p1) q_ref = order[k2], q_other = cand;
        }
        if (q_ref < 0) q_ref = last_ref, q_other = last_other;
        if (q_ref < 0) continue;  // nothing to check consistency against
        const int d_ref = std::abs(m1.xi - ref[q_ref].xi);
        const int d_other = std::abs(other[p1].xi - other[q_other].xi);
        if (std::abs(d_ref - d_other) > o.epsilon) continue;  // inconsistent: max1 stays unmatched
        // Step 5: the disparity of the matched pair; matched features are removed (uniqueness).
        m1.used = true;
        other[p1].used = true;
        last_ref = order[k];
        last_other = p1;
        const int xl = (left_ref ? m1.xi : other[p1].xi) + half, xr = (left_ref ? other[p1].xi : m1.xi) + half;
        res.disparity.data[static_cast<size_t>(y) * W + xl] = static_cast<float>(std::max(xl - xr, 0));
        if (xl - xr == 0) res.disparity.data[static_cast<size_t>(y) * W + xl] = 0;  // d = 0: at infinity
        ++stats->matches;
        accepted.push_back({order[k], p1});
      }
      // Second pass (where 2D/2 is silent about a failed consistency check): an unmatched feature
      // gets a second chance against the nearest accepted pair of the row, strongest first.
      by_xi.clear();
      for (size_t i = 0; i < accepted.size(); ++i) by_xi.push_back({ref[accepted[i].first].xi, static_cast<int>(i)});
      std::sort(by_xi.begin(), by_xi.end());
      for (size_t k = 0; k < order.size() && !accepted.empty(); ++k) {
        Feature& m1 = ref[order[k]];
        if (m1.used) continue;
        const int p1 = best_of(order[k]);
        if (p1 < 0) continue;
        // The nearest accepted pair by reference position; of equally near ones the earliest
        // accepted (binary search in `by_xi`, which holds (xi, accepted index) sorted).
        const auto it = std::lower_bound(by_xi.begin(), by_xi.end(), std::make_pair(m1.xi, -1));
        const std::pair<int, int>* anchor = nullptr;
        int nearest = 1 << 30, anchor_index = 1 << 30;
        auto consider = [&](std::vector<std::pair<int, int>>::const_iterator c) {
          const int dist = std::abs(c->first - m1.xi);
          if (dist < nearest || (dist == nearest && c->second < anchor_index))
            nearest = dist, anchor_index = c->second, anchor = &accepted[static_cast<size_t>(c->second)];
        };
        // Every entry at the nearest distance on either side (equal xi can repeat).
        for (auto c = it; c != by_xi.end() && c->first - m1.xi <= nearest; ++c) consider(c);
        for (auto c = it; c != by_xi.begin();) {
          --c;
          if (m1.xi - c->first > nearest) break;
          consider(c);
        }
        const int d_ref = std::abs(m1.xi - ref[anchor->first].xi);
        const int d_other = std::abs(other[p1].xi - other[anchor->second].xi);
        if (std::abs(d_ref - d_other) > o.epsilon) continue;
        m1.used = true;
        other[p1].used = true;
        const int xl = (left_ref ? m1.xi : other[p1].xi) + half, xr = (left_ref ? other[p1].xi : m1.xi) + half;
        if (xl - xr > 0) res.disparity.data[static_cast<size_t>(y) * W + xl] = static_cast<float>(xl - xr);
        ++stats->matches;
        const std::pair<int, int> entry{m1.xi, static_cast<int>(accepted.size())};
        by_xi.insert(std::upper_bound(by_xi.begin(), by_xi.end(), entry), entry);
        accepted.push_back({order[k], p1});
      }
    }
  };
  const int H = left_in.height;
  if (o.threads >= 2 && H >= 2) {
    StereoStats second_half;
    std::thread second(rows, H / 2, H, &second_half);
    rows(0, H / 2, &res.stats);
    second.join();
    res.stats.features_left += second_half.features_left;
    res.stats.features_right += second_half.features_right;
    res.stats.matches += second_half.matches;
  } else {
    rows(0, H, &res.stats);
  }
  res.stats.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace

StereoResult MatchWalshStereo(const GrayImage& left, const GrayImage& right, const WalshStereoOptions& o) {
  switch (o.window) {
    case 4: return Match<4>(left, right, o);
    case 8: return Match<8>(left, right, o);
    default: return Match<16>(left, right, o);  // ValidateStereo admits 4, 8 and 16 only
  }
}

std::vector<std::array<double, 3>> DisparityToPoints(const GrayImage& d, const StereoCamera& c) {
  std::vector<std::array<double, 3>> out;
  for (int y = 0; y < d.height; ++y)
    for (int x = 0; x < d.width; ++x) {
      const double v = d.at(x, y);
      if (v <= 0) continue;
      const double Z = c.focal_px * c.baseline_m / v;
      out.push_back({(x - c.cx) * Z / c.focal_px, (y - c.cy) * Z / c.focal_px, Z});
    }
  return out;
}

}  // namespace cairn::perception
