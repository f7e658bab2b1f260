#include "cairn/planning/arm_world.h"

#include <fcl/narrowphase/distance.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/octree/octree.h>
#include <fcl/math/bv/OBBRSS.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <limits>
#include <sstream>

#include "cairn/geometry/polygon.h"

namespace cairn::planning {

struct ArmWorld::Impl {
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  // Spheres are measured in closed form (segment-point distance): FCL answers a capsule deep
  // inside a sphere through EPA, which took seconds for a 100 m sphere and, at extreme radii,
  // looped or tripped its GJK assertions. The closed form is exact, signed and cheap.
  std::vector<SphereObstacle> spheres;
};

ArmWorld::ArmWorld() : impl_(std::make_unique<Impl>()) {}
ArmWorld::~ArmWorld() = default;
ArmWorld::ArmWorld(ArmWorld&&) noexcept = default;
ArmWorld& ArmWorld::operator=(ArmWorld&&) noexcept = default;

void ArmWorld::AddSphere(const SphereObstacle& s) { impl_->spheres.push_back(s); }

void ArmWorld::AddBox(const BoxObstacle& b) {
  auto geom = std::make_shared<fcl::Boxd>(b.size);
  impl_->objects.push_back(std::make_unique<fcl::CollisionObjectd>(geom, fcl::Transform3d(b.X_0B.matrix())));
}

void ArmWorld::AddPrism(const std::vector<Eigen::Vector2d>& polygon, double z_lo, double z_hi) {
  geometry::Ring ring;
  for (const auto& p : polygon) ring.push_back({p.x(), p.y()});
  const int n = static_cast<int>(ring.size());
  std::vector<fcl::Vector3d> vertices;
  for (const auto& p : ring) vertices.emplace_back(p.x, p.y, z_lo);
  for (const auto& p : ring) vertices.emplace_back(p.x, p.y, z_hi);
  std::vector<fcl::Triangle> triangles;
  for (const auto& t : geometry::TriangulateSimplePolygon(ring)) {
    triangles.emplace_back(t[0], t[2], t[1]);          // bottom cap
    triangles.emplace_back(n + t[0], n + t[1], n + t[2]);  // top cap
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    triangles.emplace_back(i, j, n + j);
    triangles.emplace_back(i, n + j, n + i);
  }
  auto mesh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  mesh->beginModel();
  mesh->addSubModel(vertices, triangles);
  mesh->endModel();
  impl_->objects.push_back(std::make_unique<fcl::CollisionObjectd>(mesh, fcl::Transform3d::Identity()));
}

Status ArmWorld::LoadOctree(const std::string& path) {
  auto tree = std::make_shared<octomap::OcTree>(0.1);
  if (!tree->readBinary(path)) return Error{"cannot read OctoMap binary tree '" + path + "'"};
  auto geom = std::make_shared<fcl::OcTreed>(std::shared_ptr<const octomap::OcTree>(tree));
  impl_->objects.push_back(std::make_unique<fcl::CollisionObjectd>(geom, fcl::Transform3d::Identity()));
  return Status();
}

Status ArmWorld::AddOctreeBinary(const std::string& bt_bytes) {
  auto tree = std::make_shared<octomap::OcTree>(0.1);
  std::istringstream in(bt_bytes);
  if (!tree->readBinary(in)) return Error{"cannot read an OctoMap binary stream of " + std::to_string(bt_bytes.size()) + " bytes"};
  auto geom = std::make_shared<fcl::OcTreed>(std::shared_ptr<const octomap::OcTree>(tree));
  impl_->objects.push_back(std::make_unique<fcl::CollisionObjectd>(geom, fcl::Transform3d::Identity()));
  return Status();
}

int ArmWorld::size() const { return static_cast<int>(impl_->objects.size() + impl_->spheres.size()); }

namespace {

// Link i's capsule: around the segment from frame i-1's origin to frame i's origin.
std::unique_ptr<fcl::CollisionObjectd> LinkCapsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                                   double radius) {
  const Eigen::Vector3d axis = b - a;
  const double len = axis.norm();
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.translation() = 0.5 * (a + b);
  if (len > 1e-12)
    X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis / len).toRotationMatrix();
  std::shared_ptr<fcl::CollisionGeometryd> geom;
  if (len > 1e-9) geom = std::make_shared<fcl::Capsuled>(radius, len);
  else geom = std::make_shared<fcl::Sphered>(std::max(radius, 1e-6));
  return std::make_unique<fcl::CollisionObjectd>(geom, X);
}

}  // namespace

std::vector<ObstaclePoint> ArmWorld::ObstaclePoints(const geometry::SerialChain& chain,
                                                    const std::vector<Eigen::Isometry3d>& X_0F, double max_range,
                                                    double default_radius) const {
  std::vector<ObstaclePoint> out;
  for (int link = 1; link <= chain.dof(); ++link) {
    const double r = chain.capsules.empty() ? default_radius : chain.capsules[link - 1].radius;
    const Eigen::Vector3d& a = X_0F[link - 1].translation();
    const Eigen::Vector3d& b = X_0F[link].translation();
    for (const auto& sphere : impl_->spheres) {
      // Nearest point of the link's axis segment to the centre, then out along the joining line.
      const Eigen::Vector3d ab = b - a;
      const double len2 = ab.squaredNorm();
      const double t = len2 > 0 ? std::clamp((sphere.center_0 - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      const Eigen::Vector3d axis_point = a + t * ab;
      Eigen::Vector3d n = sphere.center_0 - axis_point;
      const double centre_distance = n.norm();
      n = centre_distance > 1e-12 ? Eigen::Vector3d(n / centre_distance) : Eigen::Vector3d::UnitZ();
      const double distance = centre_distance - r - sphere.radius;
      if (!(distance < max_range)) continue;
      ObstaclePoint o;
      o.link = link;
      o.p_0 = axis_point + r * n;
      o.obstacle_0 = sphere.center_0 - sphere.radius * n;
      o.distance = distance;
      out.push_back(o);
    }
    const auto capsule = LinkCapsule(a, b, r);
    for (const auto& obj : impl_->objects) {
      fcl::DistanceRequestd request(true);
      fcl::DistanceResultd result;
      fcl::distance(capsule.get(), obj.get(), request, result);
      if (result.min_distance < 0) {  // in contact: FCL says -1; ask for the penetration depth
        request.enable_signed_distance = true;
        result.clear();
        fcl::distance(capsule.get(), obj.get(), request, result);
      }
      if (!(result.min_distance < max_range)) continue;
      ObstaclePoint o;
      o.link = link;
      o.p_0 = result.nearest_points[0];
      o.obstacle_0 = result.nearest_points[1];
      o.distance = result.min_distance;
      out.push_back(o);
    }
  }
  return out;
}

double ArmWorld::MinClearance(const geometry::SerialChain& chain, const std::vector<Eigen::Isometry3d>& X_0F,
                              double default_radius) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& o : ObstaclePoints(chain, X_0F, std::numeric_limits<double>::infinity(), default_radius))
    best = std::min(best, o.distance);
  return best;
}

}  // namespace cairn::planning
