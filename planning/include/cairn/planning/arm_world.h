#pragma once
// The arm's surroundings for clearance queries: spheres, boxes and an optional OctoMap (.bt), with
// distances from the link capsules computed by FCL (fcl::Capsule against fcl::Box, prisms and
// fcl::OcTree) and, for spheres, in closed form (exact and signed at any size, where FCL's EPA
// was slow or asserted for deep penetration). The obstacle points of 1D/1 are the nearest pairs.
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/geometry/serial_chain.h"
#include "cairn/planning/null_space_avoidance.h"

namespace cairn::planning {

struct SphereObstacle {
  Eigen::Vector3d center_0 = Eigen::Vector3d::Zero();
  double radius = 0;
};

struct BoxObstacle {
  Eigen::Isometry3d X_0B = Eigen::Isometry3d::Identity();  // box centre and axes
  Eigen::Vector3d size = Eigen::Vector3d::Ones();          // full edge lengths
};

class ArmWorld {
 public:
  ArmWorld();
  ~ArmWorld();
  ArmWorld(ArmWorld&&) noexcept;
  ArmWorld& operator=(ArmWorld&&) noexcept;

  void AddSphere(const SphereObstacle& s);
  void AddBox(const BoxObstacle& b);
  /// A crater column (foundation issue): the polygon (base-frame x, y; validated, may be concave)
  /// extruded from z_lo to z_hi, as an FCL triangle mesh.
  void AddPrism(const std::vector<Eigen::Vector2d>& polygon, double z_lo, double z_hi);
  /// Loads an OctoMap binary tree; occupied leaves become obstacles. Returns an error message.
  Status LoadOctree(const std::string& path);
  /// The same from an OctoMap binary stream (`.bt` bytes, e.g. a copy of cairnd's live map).
  Status AddOctreeBinary(const std::string& bt_bytes);
  int size() const;

  /// Nearest point pairs between every link capsule (radius from the chain, default
  /// `default_radius`) and every obstacle closer than `max_range`; distance is surface clearance
  /// (negative when penetrating, as far as FCL reports it; 0 on contact).
  std::vector<ObstaclePoint> ObstaclePoints(const geometry::SerialChain& chain,
                                            const std::vector<Eigen::Isometry3d>& X_0F, double max_range,
                                            double default_radius = 0.04) const;

  /// Smallest capsule-to-obstacle clearance over all links (inf when the world is empty).
  double MinClearance(const geometry::SerialChain& chain, const std::vector<Eigen::Isometry3d>& X_0F,
                      double default_radius = 0.04) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cairn::planning
