// The world model over OctoMap. OctoMap is included here and by the insertion (ray_keys.cc) and
// the .bt writer (bt_writer.cc) behind their detail/ headers; no public header includes it.
#include "cairn/perception/world_model.h"
#include "cairn/perception/point_cloud_io.h"

#include "cairn/perception/bounded_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include "cairn/geometry/polygon.h"

#include <octomap/OcTree.h>
#include <octomap/ScanGraph.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <unordered_map>

#include "cairn/perception/octomap_quiet.h"
#include "detail/bt_writer.h"
#include "detail/ray_keys.h"

namespace cairn::perception {
namespace {

using detail_quiet::QuietOctoMap;
using detail_quiet::QuietStderrFd;
using detail::Code;
using detail::P;
using detail::Key;
using detail::Spread;


Eigen::Vector3d E(const octomap::point3d& p) { return {p.x(), p.y(), p.z()}; }

// OctoMap's coordToKeyChecked converts resolution_factor * coordinate to int before its range
// check: undefined for NaN, inf or anything beyond int's range. Every coordinate that comes from
// outside is tested here first (inside the tree's addressable cube of +-32768 voxels).
bool InsideTree(const octomap::OcTree& t, const octomap::point3d& p) {
  const double extent = 32767.0 * t.getResolution();
  for (int i = 0; i < 3; ++i)
    if (!(std::abs(double(p(i))) < extent)) return false;
  return true;
}

void Apply(octomap::OcTree& t, const SensorModel& m) {
  t.setProbHit(m.prob_hit);
  t.setProbMiss(m.prob_miss);
  t.setClampingThresMin(m.clamp_min);
  t.setClampingThresMax(m.clamp_max);
}

}  // namespace

Status ValidateSensorModel(const SensorModel& m) {
  for (double v : {m.prob_hit, m.prob_miss, m.clamp_min, m.clamp_max})
    if (!(v > 0 && v < 1)) return Error{"sensor model probabilities must lie in (0, 1), got " + geometry::FullPrecision(v)};
  if (!(m.prob_miss < 0.5 && m.prob_hit > 0.5))
    return Error{"sensor model needs prob_miss < 0.5 < prob_hit (got " + geometry::FullPrecision(m.prob_miss) + ", " + geometry::FullPrecision(m.prob_hit) + ")"};
  if (!(m.clamp_min < m.clamp_max)) return Error{"clamp_min must be below clamp_max"};
  return Status();
}

struct WorldModel::Impl {
  std::unique_ptr<octomap::OcTree> tree;
  SensorModel model;
  std::vector<geometry::Ring> craters;
  std::vector<octomap::OcTreeKey> crater_keys;
  double crater_depth = 0.5;
  std::function<bool(const Eigen::Vector3d&)> owned;  // SetCraterColumnOwner; empty: every voxel
  std::unordered_map<uint64_t, bool> changes;  // change detection of the bulk insertion path
  bool track_changes = false;

  bool InColumn(const octomap::point3d& p) const {
    if (craters.empty() || !InsideTree(*tree, p)) return false;
    octomap::OcTreeKey k;
    if (!tree->coordToKeyChecked(p, k)) return false;
    const octomap::point3d c = tree->keyToCoord(k);
    if (!(c.z() > -crater_depth && c.z() < 0)) return false;
    if (owned && !owned(E(c))) return false;
    for (const auto& ring : craters)
      if (geometry::RingContains(ring, {c.x(), c.y()})) return true;
    return false;
  }

  // The sensor tree with the crater columns written in (exports, comparisons).
  std::unique_ptr<octomap::OcTree> Composed() const {
    auto t = std::make_unique<octomap::OcTree>(*tree);
    if (crater_keys.empty()) return t;
    for (const auto& k : crater_keys) t->setNodeValue(k, t->getClampingThresMaxLog(), true);
    t->updateInnerOccupancy();
    return t;
  }

  // Voxels of the crater columns (cell centres inside a polygon, z from -depth to 0).
  std::vector<octomap::OcTreeKey> ColumnKeys(const std::vector<geometry::Ring>& craters, double depth) const {
    std::vector<octomap::OcTreeKey> keys;
    const double r = tree->getResolution();
    for (const auto& ring : craters) {
      double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
      for (const auto& v : ring) x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
      for (double x = std::floor(x0 / r) * r + r / 2; x <= x1; x += r)
        for (double y = std::floor(y0 / r) * r + r / 2; y <= y1; y += r) {
          if (!geometry::RingContains(ring, {x, y})) continue;
          for (double z = -depth + r / 2; z < 0; z += r) {
            octomap::OcTreeKey k;
            if (tree->coordToKeyChecked(octomap::point3d(float(x), float(y), float(z)), k)) keys.push_back(k);
          }
        }
    }
    // Overlapping craters share cells: each voxel once (a box query lists it once).
    std::sort(keys.begin(), keys.end(), [](const octomap::OcTreeKey& a, const octomap::OcTreeKey& b) { return Code(a) < Code(b); });
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    if (owned)
      keys.erase(std::remove_if(keys.begin(), keys.end(), [&](const octomap::OcTreeKey& k) { return !owned(E(tree->keyToCoord(k))); }),
                 keys.end());
    return keys;
  }
};

WorldModel::WorldModel(double resolution, SensorModel model) : impl_(std::make_unique<Impl>()) {
  impl_->tree = std::make_unique<octomap::OcTree>(resolution);
  impl_->model = model;
  Apply(*impl_->tree, model);
  impl_->tree->enableChangeDetection(false);
}
WorldModel::~WorldModel() = default;
WorldModel::WorldModel(WorldModel&&) noexcept = default;
WorldModel& WorldModel::operator=(WorldModel&&) noexcept = default;

double WorldModel::resolution() const { return impl_->tree->getResolution(); }
const SensorModel& WorldModel::sensor_model() const { return impl_->model; }

namespace {

// Refuses what OctoMap's ray casting cannot take (its key conversion and KeyRay are undefined or
// assert past these limits); nullopt when the cloud can be inserted.
Status CheckPointCloud(const octomap::OcTree& t, const std::vector<Eigen::Vector3d>& points,
                       const Eigen::Vector3d& origin, double max_range, const SensorModel* model) {
  if (!origin.allFinite()) return Error{"sensor origin is not finite"};
  if (points.size() > 50000000) return Error{"more than 50 million points in one cloud"};
  for (size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite()) return Error{"point " + std::to_string(i) + " is not finite"};
  if (std::isnan(max_range)) return Error{"max_range is NaN"};
  if (model)
    CAIRN_RETURN_IF_ERROR(ValidateSensorModel(*model));
  // Every ray end must lie in the addressable cube (InsideTree): OctoMap's key conversion is
  // undefined beyond it. With a max range the rays are cut at origin + max_range.
  const double extent = 32767.0 * t.getResolution();
  if (!InsideTree(t, P(origin))) return Error{"sensor origin is outside the map's extent of +-" + std::to_string(extent) + " m"};
  if (max_range > 0) {
    if (!(max_range < extent)) return Error{"max_range " + std::to_string(max_range) + " m exceeds the map's extent"};
    // A cut ray a few float ulps long has no direction in OctoMap's float arithmetic (its DDA then
    // never ends: the KeyRay assertion; found by the sensor-sample fuzzer). No sensor sees less
    // than a millimetre.
    if (max_range < 1e-3)
      return Error{"max_range " + geometry::FullPrecision(max_range) + " m is below 1 mm (0 or negative: unlimited)"};
    for (int k = 0; k < 3; ++k)
      if (!(std::abs(origin[k]) + max_range < extent))
        return Error{"rays of max_range " + std::to_string(max_range) + " m from the origin leave the map's extent"};
  }
  // OctoMap's KeyRay holds at most 100,000 keys and asserts past that (computeRayKeys). Its 3-D
  // DDA visits up to |dx| + |dy| + |dz| voxels, and a diagonal across the addressable cube is
  // 196,000 of them: rays (cut at max_range) over 90,000 voxels in that L1 sense are refused.
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d d = points[i] - origin;
    const double length = d.norm();
    const double scale = (max_range > 0 && length > max_range) ? max_range / length : 1.0;
    const double steps = scale * d.lpNorm<1>() / t.getResolution();
    if (!(steps < 90000))
      return Error{"ray " + std::to_string(i) + " crosses " + std::to_string(steps) + " voxels; at most 90000 (OctoMap's KeyRay)"};
    // OctoMap normalises the ray in float: a ray of a few float ulps (near 0) has norm 0 there, its
    // direction becomes NaN and the DDA never ends (the KeyRay assertion). Such rays are refused.
    const octomap::point3d df = P(points[i]) - P(origin);
    if (df.norm() < 1e-6f && !(P(points[i]) == P(origin)))
      return Error{"ray " + std::to_string(i) + " is shorter than 1 micrometre but not empty"};
    if (max_range > 0 && !(df.norm() <= float(max_range))) {
      // The ray as ComputeUpdateSorted cuts it, in the same float arithmetic.
      const octomap::point3d end = P(origin) + df.normalized() * float(max_range);
      const octomap::point3d cut = end - P(origin);
      if (!(cut.norm() >= 1e-6f) && !(end == P(origin)))
        return Error{"ray " + std::to_string(i) + " cut at max_range is shorter than 1 micrometre but not empty"};
    }
  }
  if (max_range <= 0) {
    for (size_t i = 0; i < points.size(); ++i)
      if (!InsideTree(t, P(points[i])))
        return Error{"point " + std::to_string(i) + " is outside the map's extent of +-" + std::to_string(extent) +
               " m (give a max_range to cut such rays)"};
  }
  return Status();
}

}  // namespace

Status WorldModel::ComputePointCloudUpdate(const std::vector<Eigen::Vector3d>& points,
                                           const Eigen::Vector3d& origin, double max_range,
                                           VoxelUpdate* update, const SensorModel* model, size_t ground) const {
  CAIRN_RETURN_IF_ERROR(CheckPointCloud(*impl_->tree, points, origin, max_range, model));
  if (ground > points.size())
    return Error{std::to_string(ground) + " ground points in a cloud of " + std::to_string(points.size())};
  update->model = model ? *model : impl_->model;
  detail::ComputeUpdateSorted(*impl_->tree, points, P(origin), max_range, &update->free, &update->occupied,
                              detail::FreeKeySet::kAuto, ground);
  return Status();
}

Status WorldModel::ValidatePointCloud(const std::vector<Eigen::Vector3d>& points,
                                      const Eigen::Vector3d& origin, double max_range) const {
  return CheckPointCloud(*impl_->tree, points, origin, max_range, nullptr);
}

VoxelUpdate WorldModel::ComputeVoxelUpdate(const std::vector<Eigen::Vector3d>& free_W,
                                           const std::vector<Eigen::Vector3d>& occ_W, const SensorModel& model) const {
  const auto& t = *impl_->tree;
  // One update per voxel per reading, occupied winning (as in a point cloud).
  VoxelUpdate u;
  u.model = model;
  std::vector<uint64_t> free;
  octomap::OcTreeKey k;
  for (const auto& p : occ_W)
    if (InsideTree(t, P(p)) && t.coordToKeyChecked(P(p), k)) u.occupied.push_back(Code(k));
  for (const auto& p : free_W)
    if (InsideTree(t, P(p)) && t.coordToKeyChecked(P(p), k)) free.push_back(Code(k));
  std::sort(u.occupied.begin(), u.occupied.end());
  u.occupied.erase(std::unique(u.occupied.begin(), u.occupied.end()), u.occupied.end());
  std::sort(free.begin(), free.end());
  free.erase(std::unique(free.begin(), free.end()), free.end());
  std::set_difference(free.begin(), free.end(), u.occupied.begin(), u.occupied.end(), std::back_inserter(u.free));
  return u;
}

void WorldModel::ApplyUpdate(const VoxelUpdate& u) {
  auto& t = *impl_->tree;
  Apply(t, u.model);
  detail::ApplySorted(t, u.free, u.occupied, impl_->track_changes ? &impl_->changes : nullptr);
  Apply(t, impl_->model);
}

Status WorldModel::InsertPointCloud(const std::vector<Eigen::Vector3d>& points,
                                    const Eigen::Vector3d& origin, double max_range, bool fast,
                                    const SensorModel* model, size_t ground) {
  if (fast) {
    VoxelUpdate u;
    CAIRN_RETURN_IF_ERROR(ComputePointCloudUpdate(points, origin, max_range, &u, model, ground));
    ApplyUpdate(u);
    return Status();
  }
  if (ground > 0) return Error{"OctoMap's insertPointCloud (--plain) has no ground points; Cairn's insertion has"};
  auto& t = *impl_->tree;
  CAIRN_RETURN_IF_ERROR(CheckPointCloud(t, points, origin, max_range, model));
  if (model) Apply(t, *model);
  octomap::Pointcloud cloud;
  cloud.reserve(points.size());
  for (const auto& p : points) cloud.push_back(P(p));
  t.insertPointCloud(cloud, P(origin), max_range, false, false);
  if (model) Apply(t, impl_->model);
  return Status();
}

Result<std::vector<GraphScan>> ReadScanGraph(const std::string& path) {
  octomap::ScanGraph graph;
  // OctoMap's reader asserts on a truncated graph and reserves whatever a count says.
  CAIRN_RETURN_IF_ERROR(CheckScanGraphFile(path));
  bool read = false;
  {
    QuietOctoMap quiet;
    QuietStderrFd quiet_fd;
    read = graph.readBinary(path);
  }
  if (!read) {
    return Error{"cannot read OctoMap ScanGraph " + path};
  }
  std::vector<GraphScan> scans;
  scans.reserve(graph.size());
  for (auto it = graph.begin(); it != graph.end(); ++it) {
    // graph2tree: transform the scan into the global frame; the sensor sits at the pose.
    const octomath::Pose6D pose = (*it)->pose;
    (*it)->scan->transform(pose);
    GraphScan s;
    s.origin_W = E(pose.trans());
    s.points_W.reserve((*it)->scan->size());
    for (const auto& p : *(*it)->scan) s.points_W.push_back(E(p));
    scans.push_back(std::move(s));
  }
  return scans;
}

Result<int> WorldModel::InsertScanGraph(const std::string& path, double max_range, bool fast,
                                               const std::function<void(int, int)>& progress) {
  auto scans = ReadScanGraph(path);
  if (!scans) return scans.error();
  const int total = static_cast<int>(scans->size());
  int done = 0;
  for (auto& scan : *scans) {
    if (Status e = InsertPointCloud(scan.points_W, scan.origin_W, max_range, fast); !e.ok()) {
      return Error{"scan " + std::to_string(done) + ": " + e.message()};
    }
    std::vector<Eigen::Vector3d>().swap(scan.points_W);  // release as we go: the tree grows, the scans shrink
    ++done;
    if (progress) progress(done, total);
  }
  return done;
}

void WorldModel::UpdateVoxels(const std::vector<Eigen::Vector3d>& free_W, const std::vector<Eigen::Vector3d>& occ_W,
                              const SensorModel& model) {
  ApplyUpdate(ComputeVoxelUpdate(free_W, occ_W, model));
}

Status WorldModel::SetCraters(const std::vector<geometry::Ring>& craters, double depth) {
  if (!(depth > 0) || !std::isfinite(depth)) return Error{"crater depth must be positive, got " + geometry::FullPrecision(depth)};
  for (size_t i = 0; i < craters.size(); ++i)
    CAIRN_RETURN_IF_ERROR(geometry::ValidatePolygon(craters[i], static_cast<int>(i)));
  // Columns are a layer over the sensor tree, composed on export and consulted by every query,
  // so replacing craters never has to delete tree nodes (OctoMap's deleteNode asserts on
  // emptied inner nodes).
  impl_->crater_keys = impl_->ColumnKeys(craters, depth);
  impl_->craters = craters;
  impl_->crater_depth = depth;
  return Status();
}

void WorldModel::RestoreCraterLayer(const std::vector<geometry::Ring>& craters, double depth) {
  impl_->craters = craters;
  impl_->crater_depth = depth;
  impl_->crater_keys = impl_->ColumnKeys(craters, depth);
}
void WorldModel::SetCraterColumnOwner(std::function<bool(const Eigen::Vector3d&)> owned) {
  impl_->owned = std::move(owned);
  impl_->crater_keys = impl_->ColumnKeys(impl_->craters, impl_->crater_depth);
}

const std::vector<geometry::Ring>& WorldModel::craters() const { return impl_->craters; }
double WorldModel::crater_depth() const { return impl_->crater_depth; }

bool WorldModel::InCrater(geometry::Vec2 p) const {
  for (const auto& ring : impl_->craters)
    if (geometry::RingContains(ring, p)) return true;
  return false;
}

Occupancy WorldModel::At(const Eigen::Vector3d& p, double* probability) const {
  if (!InsideTree(*impl_->tree, P(p))) {
    if (probability) *probability = 0.5;
    return Occupancy::kUnknown;  // outside the addressable cube: never observed
  }
  if (impl_->InColumn(P(p))) {
    if (probability) *probability = impl_->tree->getClampingThresMax();
    return Occupancy::kOccupied;
  }
  const octomap::OcTreeNode* n = impl_->tree->search(P(p));
  if (!n) {
    if (probability) *probability = 0.5;
    return Occupancy::kUnknown;
  }
  if (probability) *probability = n->getOccupancy();
  return impl_->tree->isNodeOccupied(n) ? Occupancy::kOccupied : Occupancy::kFree;
}

std::optional<Eigen::Vector3d> WorldModel::CastRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                                   double max_range) const {
  std::optional<Eigen::Vector3d> best;
  if (!InsideTree(*impl_->tree, P(origin)) || !direction.allFinite() || !(direction.norm() > 0)) return best;
  octomap::point3d end;
  if (impl_->tree->castRay(P(origin), P(direction), end, true, max_range)) best = E(end);
  if (!impl_->craters.empty()) {
    const Eigen::Vector3d d = direction.normalized();
    const double step = resolution() / 4, limit = best ? (*best - origin).norm() : max_range;
    for (double s = 0; s <= limit; s += step)
      if (impl_->InColumn(P(origin + s * d))) {
        octomap::OcTreeKey k;
        impl_->tree->coordToKeyChecked(P(origin + s * d), k);
        return E(impl_->tree->keyToCoord(k));
      }
  }
  return best;
}

std::vector<Eigen::Vector3d> WorldModel::OccupiedInBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                                       size_t limit) const {
  std::vector<Eigen::Vector3d> out;
  auto& t = *impl_->tree;
  for (auto it = t.begin_leafs_bbx(P(lo), P(hi)), end = t.end_leafs_bbx(); it != end && out.size() < limit; ++it)
    if (t.isNodeOccupied(*it) && !impl_->InColumn(it.getCoordinate())) out.push_back(E(it.getCoordinate()));
  for (const auto& k : impl_->crater_keys) {
    const Eigen::Vector3d c = E(t.keyToCoord(k));
    if (out.size() < limit && (c.array() >= lo.array()).all() && (c.array() <= hi.array()).all()) out.push_back(c);
  }
  return out;
}

OccupancyGrid WorldModel::Slice(double z, double x0, double y0, double x1, double y1) const {
  OccupancyGrid g;
  const double r = resolution();
  g.resolution = r;
  g.x0 = std::floor(x0 / r) * r;
  g.y0 = std::floor(y0 / r) * r;
  g.width = std::max(1, static_cast<int>(std::ceil((x1 - g.x0) / r)));
  g.height = std::max(1, static_cast<int>(std::ceil((y1 - g.y0) / r)));
  g.data.assign(static_cast<size_t>(g.width) * g.height, -1);
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i) {
      const octomap::point3d q(float(g.x0 + (i + 0.5) * r), float(g.y0 + (j + 0.5) * r), float(z));
      const auto* n = impl_->tree->search(q);
      if (impl_->InColumn(q)) g.data[static_cast<size_t>(j) * g.width + i] = 100;
      else if (n) g.data[static_cast<size_t>(j) * g.width + i] = static_cast<int8_t>(std::lround(100 * n->getOccupancy()));
    }
  return g;
}

MapStats WorldModel::Stats() const {
  MapStats s;
  const auto composed = impl_->crater_keys.empty() ? nullptr : impl_->Composed();
  auto& t = composed ? *composed : *impl_->tree;
  s.resolution = t.getResolution();
  s.nodes = t.size();
  s.memory_bytes = t.memoryUsage();
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it) {
    ++s.leaves;
    if (t.isNodeOccupied(*it)) ++s.occupied_leaves;
    else ++s.free_leaves;
  }
  if (s.leaves) {
    double x, y, z;
    t.getMetricMin(x, y, z);
    s.min = {x, y, z};
    t.getMetricMax(x, y, z);
    s.max = {x, y, z};
  }
  s.craters = static_cast<int>(impl_->craters.size());
  return s;
}

void WorldModel::ForEachLeaf(const std::function<void(const LeafView&)>& f) const {
  const auto composed = impl_->crater_keys.empty() ? nullptr : impl_->Composed();
  const auto& t = composed ? *composed : *impl_->tree;
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it)
    f({E(it.getCoordinate()), it.getSize(), static_cast<int>(it.getDepth()), t.isNodeOccupied(*it)});
}

std::vector<std::pair<Eigen::Vector3d, double>> WorldModel::OccupiedLeaves() const {
  std::vector<std::pair<Eigen::Vector3d, double>> out;
  const auto composed = impl_->Composed();
  auto& t = *composed;
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it)
    if (t.isNodeOccupied(*it)) out.push_back({E(it.getCoordinate()), it.getSize()});
  return out;
}

std::vector<std::pair<Eigen::Vector3d, double>> WorldModel::SensorOccupiedLeaves(const Eigen::Vector3d& lo,
                                                                                 const Eigen::Vector3d& hi) const {
  std::vector<std::pair<Eigen::Vector3d, double>> out;
  auto& t = *impl_->tree;
  if (t.size() == 0) return out;
  double x0, y0, z0, x1, y1, z1;
  t.getMetricMin(x0, y0, z0);
  t.getMetricMax(x1, y1, z1);
  const Eigen::Vector3d a = lo.cwiseMax(Eigen::Vector3d(x0, y0, z0)), b = hi.cwiseMin(Eigen::Vector3d(x1, y1, z1));
  if ((a.array() > b.array()).any()) return out;
  for (auto it = t.begin_leafs_bbx(P(a), P(b)), end = t.end_leafs_bbx(); it != end; ++it)
    if (t.isNodeOccupied(*it)) out.push_back({E(it.getCoordinate()), it.getSize()});
  return out;
}

void WorldModel::EnableChangeTracking(bool on) {
  impl_->track_changes = on;
  impl_->tree->enableChangeDetection(on);
  if (!on) impl_->changes.clear();
}

std::vector<VoxelChange> WorldModel::TakeChanges() {
  std::vector<VoxelChange> out;
  auto& t = *impl_->tree;
  std::unordered_map<uint64_t, bool> all = impl_->changes;
  for (auto it = t.changedKeysBegin(); it != t.changedKeysEnd(); ++it) all[Code(it->first)] = it->second;
  for (const auto& [code, created] : all) {
    const octomap::OcTreeKey k = Key(code);
    const auto* n = t.search(k);
    out.push_back({E(t.keyToCoord(k)), n ? n->getLogOdds() : 0.0f});
  }
  t.resetChangeDetection();
  impl_->changes.clear();
  return out;
}

Status WorldModel::WriteBinary(const std::string& path) const {
  const std::string bytes = BinaryBytes();
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f || !f.write(bytes.data(), static_cast<std::streamsize>(bytes.size())) || !f.flush())
    return Error{"cannot write " + path};
  return Status();
}

Status WorldModel::WriteFull(const std::string& path) const {
  QuietStderrFd quiet_fd;
  if (!impl_->Composed()->write(path)) {
    return Error{"cannot write " + path};
  }
  return Status();
}

std::string WorldModel::BinaryBytes() const {
  // OctoMap's writeBinary converts the tree in place: a const map would need a copy of its tree.
  if (impl_->crater_keys.empty()) return detail::MaxLikelihoodBinary(*impl_->tree);
  return detail::MaxLikelihoodBinary(*impl_->Composed());
}

std::string WorldModel::FullBytes() const {
  std::ostringstream s;
  impl_->tree->write(s);  // the sensor tree; the crater layer travels separately (snapshots)
  return s.str();
}

std::string WorldModel::FullData() const {
  std::ostringstream s;
  const auto composed = impl_->crater_keys.empty() ? nullptr : impl_->Composed();
  (composed ? *composed : *impl_->tree).writeData(s);
  return s.str();
}

Result<WorldModel> WorldModel::FromFullBytes(const std::string& bytes) {
  CAIRN_RETURN_IF_ERROR(CheckOctreeHeader(bytes));
  std::istringstream s(bytes);
  QuietOctoMap quiet;
  std::unique_ptr<octomap::AbstractOcTree> a(octomap::AbstractOcTree::read(s));
  auto* t = dynamic_cast<octomap::OcTree*>(a.get());
  if (!t) {
    return Error{"not an OctoMap OcTree stream"};
  }
  a.release();
  WorldModel w(t->getResolution());
  w.impl_->tree.reset(t);
  w.impl_->model = {t->getProbHit(), t->getProbMiss(), t->getClampingThresMin(), t->getClampingThresMax()};
  w.impl_->tree->enableChangeDetection(false);
  return w;
}

Result<WorldModel> WorldModel::Read(const std::string& path) {
  const bool binary = path.size() > 3 && path.substr(path.size() - 3) == ".bt";
  // Read through the bounded reader (no FIFO, no device, capped size) and check the header
  // before OctoMap allocates from it; OctoMap then parses from memory.
  auto bytes = ReadRegularFile(path, kMaxInputFileBytes);
  if (!bytes) return bytes.error();
  if (Status e = CheckOctreeHeader(*bytes); !e.ok()) {
    return Error{path + ": " + e.message()};
  }
  WorldModel w(0.1);
  std::istringstream s(*bytes);
  if (binary) {
    auto tree = std::make_unique<octomap::OcTree>(0.1);
    QuietOctoMap quiet;
    if (!tree->readBinary(s)) {
      return Error{"cannot read OctoMap binary tree " + path};
    }
    w.impl_->tree = std::move(tree);
  } else {
    QuietOctoMap quiet;
    std::unique_ptr<octomap::AbstractOcTree> a(octomap::AbstractOcTree::read(s));
    auto* t = dynamic_cast<octomap::OcTree*>(a.get());
    if (!t) {
      return Error{"cannot read " + path + " as an OcTree (.ot)"};
    }
    a.release();
    w.impl_->tree.reset(t);
  }
  w.impl_->model = {w.impl_->tree->getProbHit(), w.impl_->tree->getProbMiss(), w.impl_->tree->getClampingThresMin(),
                    w.impl_->tree->getClampingThresMax()};
  return w;
}

Result<WorldModel> WorldModel::FromBinaryBytes(const std::string& bytes) {
  CAIRN_RETURN_IF_ERROR(CheckOctreeHeader(bytes));
  WorldModel w(0.1);
  std::istringstream s(bytes);
  QuietOctoMap quiet;
  if (!w.impl_->tree->readBinary(s)) {
    return Error{"not an OctoMap binary stream"};
  }
  w.impl_->tree->enableChangeDetection(false);
  return w;
}

namespace {

// OctoMap creates a root only inside updateNode; merging tiles needs an empty root to hang
// subtrees from. The root pointer and size are protected members of OcTreeBaseImpl, reached
// through a member pointer formed in a derived class (no object of this type is ever made).
struct TreeInternals : octomap::OcTree {
  static octomap::OcTreeNode* EnsureRoot(octomap::OcTree& t, bool* created) {
    auto root = &TreeInternals::root;
    auto size = &TreeInternals::tree_size;
    auto changed = &TreeInternals::size_changed;
    *created = !(t.*root);
    if (*created) {
      t.*root = new octomap::OcTreeNode();
      ++(t.*size);
      t.*changed = true;
    }
    return t.*root;
  }
};

}  // namespace

std::vector<OctreeLeaf> WorldModel::Leaves() const {
  std::vector<OctreeLeaf> out;
  const auto& t = *impl_->tree;
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it)
    out.push_back({Code(it.getKey()), static_cast<int>(it.getDepth()), it->getLogOdds()});
  return out;
}

Status WorldModel::AddLeaves(const std::vector<OctreeLeaf>& leaves) {
  auto& t = *impl_->tree;
  const int D = static_cast<int>(t.getTreeDepth());
  Status error;
  for (const auto& leaf : leaves) {
    if (leaf.depth < 0 || leaf.depth > D || !std::isfinite(leaf.log_odds)) {
      error = Error{"leaf " + std::to_string(leaf.code) + " has depth " + std::to_string(leaf.depth) + " or a non-finite value"};
      break;
    }
    bool fresh = false;
    octomap::OcTreeNode* node = TreeInternals::EnsureRoot(t, &fresh);
    bool overlap = leaf.depth == 0 && !fresh;
    for (int d = 0; d < leaf.depth && !overlap; ++d) {
      const unsigned idx = static_cast<unsigned>((leaf.code >> (3 * (D - 1 - d))) & 7);
      const bool exists = t.nodeChildExists(node, idx);
      if (exists) {
        if (d + 1 == leaf.depth) overlap = true;  // the leaf itself is already there
      } else {
        if (!t.nodeHasChildren(node) && !fresh) overlap = true;  // inside a leaf already there
        t.createNodeChild(node, idx);
      }
      node = t.getNodeChild(node, idx);
      fresh = !exists;  // made by this descent: childless only until the next step
    }
    if (overlap) {
      error = Error{"leaf " + std::to_string(leaf.code) + " at depth " + std::to_string(leaf.depth) +
                    " overlaps a part of the map already present"};
      break;
    }
    node->setLogOdds(leaf.log_odds);
  }
  t.updateInnerOccupancy();
  detail::PruneFully(t);
  return error;
}

bool WorldModel::SameOccupancy(const WorldModel& other, double tol, std::string* diff) const {
  const auto ca = impl_->Composed(), cb = other.impl_->Composed();
  const auto& a = *ca;
  const auto& b = *cb;
  if (a.getResolution() != b.getResolution()) {
    *diff = "resolutions differ";
    return false;
  }
  auto check = [&](const octomap::OcTree& x, const octomap::OcTree& y, const char* name) {
    for (auto it = x.begin_leafs(), end = x.end_leafs(); it != end; ++it) {
      const auto* n = y.search(it.getCoordinate());
      if (!n) {
        *diff = std::string("voxel at ") + geometry::FullPrecision(it.getX()) + ", " + geometry::FullPrecision(it.getY()) + ", " + geometry::FullPrecision(it.getZ()) +
                " is known in the " + name + " map only";
        return false;
      }
      if (std::abs(n->getLogOdds() - it->getLogOdds()) > tol) {
        *diff = std::string("voxel at ") + geometry::FullPrecision(it.getX()) + ", " + geometry::FullPrecision(it.getY()) + ", " + geometry::FullPrecision(it.getZ()) +
                ": log-odds " + geometry::FullPrecision(it->getLogOdds()) + " vs " + geometry::FullPrecision(n->getLogOdds());
        return false;
      }
    }
    return true;
  };
  return check(a, b, "first") && check(b, a, "second");
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> TileBox(uint64_t tile, int depth, double resolution) {
  const octomap::OcTreeKey k = Key(tile << (3 * (16 - depth)));
  const Eigen::Vector3d lo((k[0] - 32768.0) * resolution, (k[1] - 32768.0) * resolution, (k[2] - 32768.0) * resolution);
  return {lo, lo + Eigen::Vector3d::Constant(std::ldexp(resolution, 16 - depth))};
}

std::optional<uint64_t> VoxelCodeOf(const Eigen::Vector3d& p_W, double resolution) {
  // As OctoMap's coordToKeyChecked on the float point the tree is given.
  uint64_t key[3];
  for (int i = 0; i < 3; ++i) {
    const double scaled = std::floor((1.0 / resolution) * static_cast<double>(static_cast<float>(p_W[i])));
    if (!(scaled >= -32768.0 && scaled < 32768.0)) return std::nullopt;
    key[i] = static_cast<uint64_t>(static_cast<int64_t>(scaled) + 32768);
  }
  return Spread(key[0]) | (Spread(key[1]) << 1) | (Spread(key[2]) << 2);
}

}  // namespace cairn::perception
