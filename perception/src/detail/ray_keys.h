#pragma once
// Internal to the world model (includes OctoMap): Morton codes of OcTree keys, the key sets of a
// point-cloud insertion (OctoMap's computeUpdate) and their application to a tree in one sorted
// pass. Included by world_model.cc and ray_keys.cc only.
#include <octomap/OcTree.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

namespace cairn::perception::detail {

// A point as OctoMap takes it (float): every coordinate reaches the tree through this cast.
inline octomap::point3d P(const Eigen::Vector3d& v) {
  return octomap::point3d(float(v.x()), float(v.y()), float(v.z()));
}

// Morton code of a key (3 x 16 bits, x lowest): sorting by it makes every subtree one run.
inline uint64_t Spread(uint64_t x) {
  x &= 0xffff;
  x = (x | (x << 16)) & 0x0000ff0000ffULL;
  x = (x | (x << 8)) & 0x00f00f00f00fULL;
  x = (x | (x << 4)) & 0x0c30c30c30c3ULL;
  x = (x | (x << 2)) & 0x249249249249ULL;
  return x;
}
inline uint64_t Compact(uint64_t x) {
  x &= 0x249249249249ULL;
  x = (x | (x >> 2)) & 0x0c30c30c30c3ULL;
  x = (x | (x >> 4)) & 0x00f00f00f00fULL;
  x = (x | (x >> 8)) & 0x0000ff0000ffULL;
  x = (x | (x >> 16)) & 0xffff;
  return x;
}
inline uint64_t Code(const octomap::OcTreeKey& k) {
  return Spread(k[0]) | (Spread(k[1]) << 1) | (Spread(k[2]) << 2);
}
inline octomap::OcTreeKey Key(uint64_t c) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(Compact(c)),
                            static_cast<octomap::key_type>(Compact(c >> 1)),
                            static_cast<octomap::key_type>(Compact(c >> 2)));
}

/// A key in one word, 21 bits per axis (x lowest): a step of the DDA is one add, the end test one
/// compare, and a step never carries into the next axis (keys are 16 bits).
inline uint64_t PackKey(const octomap::OcTreeKey& k) {
  return uint64_t(k[0]) | (uint64_t(k[1]) << 21) | (uint64_t(k[2]) << 42);
}
inline octomap::OcTreeKey UnpackKey(uint64_t p) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(p & 0xffff), static_cast<octomap::key_type>((p >> 21) & 0xffff),
                            static_cast<octomap::key_type>((p >> 42) & 0xffff));
}
inline uint64_t MortonOfPackedKey(uint64_t p) {
  return Spread(p & 0xffff) | (Spread((p >> 21) & 0xffff) << 1) | (Spread((p >> 42) & 0xffff) << 2);
}

/// OctoMap's computeRayKeys (OcTreeBaseImpl.hxx: the Amanatides & Woo DDA) step for step, in
/// the same float and double arithmetic, handing each key (PackKey) to `visit` instead of
/// filling a KeyRay. `key_origin` is the origin's key, already checked. False (nothing visited)
/// when the end is outside the tree, as computeRayKeys.
///
/// The axis of each step is chosen without branches: which of the three boundaries comes first
/// is close to random from step to step, and a mispredicted branch per step cost more than the
/// step. Adding 0.0 to the two boundaries not crossed leaves them exactly as they were.
template <typename Visit>
bool CastRayKeys(const octomap::OcTree& tree, const octomap::OcTreeKey& key_origin,
                 const octomap::point3d& origin, const octomap::point3d& end, Visit&& visit) {
  octomap::OcTreeKey key_end;
  if (!tree.coordToKeyChecked(end, key_end)) return false;
  if (key_origin == key_end) return true;
  octomap::point3d direction = end - origin;
  const float length = static_cast<float>(direction.norm());
  direction /= length;
  const double resolution = tree.getResolution();
  int step[3];
  double t_max[3], t_delta[3];
  for (int i = 0; i < 3; ++i) {
    step[i] = direction(i) > 0.0 ? 1 : (direction(i) < 0.0 ? -1 : 0);
    if (step[i] != 0) {
      double voxel_border = tree.keyToCoord(key_origin[i]);
      voxel_border += static_cast<float>(step[i] * resolution * 0.5);
      t_max[i] = (voxel_border - origin(i)) / direction(i);
      t_delta[i] = resolution / std::fabs(direction(i));
    } else {
      t_max[i] = t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  uint64_t key = PackKey(key_origin);
  const uint64_t last = PackKey(key_end);
  const uint64_t dx = static_cast<uint64_t>(int64_t{step[0]}), dy = static_cast<uint64_t>(int64_t{step[1]} * (int64_t{1} << 21)),
                 dz = static_cast<uint64_t>(int64_t{step[2]} * (int64_t{1} << 42));
  double tx = t_max[0], ty = t_max[1], tz = t_max[2];
  const double ux = t_delta[0], uy = t_delta[1], uz = t_delta[2], ray_length = length;
  visit(key);
  while (true) {
    // OctoMap's choice: x if tx < ty and tx < tz; else y if ty < tz; else z (ties go to z, then y).
    const bool xy = tx < ty, xz = tx < tz, yz = ty < tz;
    const bool sx = xy & xz, sy = !xy & yz, sz = !(sx | sy);
    key += ((uint64_t{0} - sx) & dx) + ((uint64_t{0} - sy) & dy) + ((uint64_t{0} - sz) & dz);
    tx += sx ? ux : 0.0;
    ty += sy ? uy : 0.0;
    tz += sz ? uz : 0.0;
    if (key == last) return true;
    // Past the ray's length without meeting key_end (accumulated rounding): OctoMap stops here.
    if (std::min(std::min(tx, ty), tz) > ray_length) return true;
    visit(key);
  }
}

/// How ComputeUpdateSorted collects the free voxels: a bitmap over the keys' bounding box (when it
/// is small against the rays' length), or hash sets; the same codes either way (tested).
/// kDenseClipped: a bitmap too small for every key, so that the keys outside it are kept apart
/// (the path a DDA that rounds past its end voxel would take; only tests ask for it).
enum class FreeKeySet { kAuto, kDense, kHashed, kDenseClipped };

/// The key sets of OctoMap's computeUpdate (non-discretised) as sorted Morton codes: rays to every
/// endpoint are free, endpoints occupied, occupied wins (the two are disjoint). Two threads.
/// The last `ground` points only clear their rays (octomap_server's ground points: no endpoint).
void ComputeUpdateSorted(const octomap::OcTree& tree, const std::vector<Eigen::Vector3d>& points_W,
                         const octomap::point3d& origin_W, double max_range,
                         std::vector<uint64_t>* free_out, std::vector<uint64_t>* occupied_out,
                         FreeKeySet free_set = FreeKeySet::kAuto, size_t ground = 0);

/// OctoMap's updateNode(key, hit, lazy_eval = false) for every code of two sorted, disjoint
/// sets, in one pass in Morton order: a subtree is pruned (or its inner values refreshed) as soon
/// as the pass leaves it, so the tree never holds more than the update's unpruned path on top of
/// a fully pruned tree. Same tree, node for node, as OctoMap's insertion; changed keys are
/// reported as OctoMap's change detection would (created: true, occupancy flipped: toggled).
void ApplySorted(octomap::OcTree& tree, const std::vector<uint64_t>& free,
                 const std::vector<uint64_t>& occupied, std::unordered_map<uint64_t, bool>* changes);

/// Every collapsible node below the root pruned, deepest first (see ray_keys.cc).
void PruneFully(octomap::OcTree& tree);

}  // namespace cairn::perception::detail
