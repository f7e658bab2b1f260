#pragma once
// Internal to the world model (includes OctoMap): Morton codes of OcTree keys, the key sets of a
// point-cloud insertion (OctoMap's computeUpdate) and their application to a tree in one sorted
// pass. Included by world_model.cc and ray_keys.cc only.
#include <octomap/OcTree.h>

#include <Eigen/Core>
#include <cstdint>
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

/// The key sets of OctoMap's computeUpdate (non-discretised) as sorted Morton codes: rays to every
/// endpoint are free, endpoints occupied, occupied wins (the two are disjoint). Two threads, a
/// hash set each, sized from the rays' length and grown when needed.
void ComputeUpdateSorted(const octomap::OcTree& tree, const std::vector<Eigen::Vector3d>& points_W,
                         const octomap::point3d& origin_W, double max_range,
                         std::vector<uint64_t>* free_out, std::vector<uint64_t>* occupied_out);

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
