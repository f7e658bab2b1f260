#pragma once
// Simulated sensors with Embree 3: a scene of triangle meshes (a runway surface with crater
// depressions, boxes, moving objects) ray-cast to produce ground-truthed inputs — textured
// stereo pairs, ultrasonic ranges, skin readings. Embree stays behind the pimpl.
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/geometry/polygon.h"
#include "cairn/geometry/serial_chain.h"
#include "cairn/perception/range_sensor_models.h"
#include "cairn/perception/walsh_stereo.h"

namespace cairn::sim {

struct RayHit {
  double distance = 0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  unsigned geometry = 0;
};

class EmbreeScene {
 public:
  EmbreeScene();
  ~EmbreeScene();
  EmbreeScene(EmbreeScene&&) noexcept;
  EmbreeScene& operator=(EmbreeScene&&) noexcept;

  /// A triangle mesh; `texture_seed` picks the procedural texture used by stereo renders.
  unsigned AddMesh(const std::vector<Eigen::Vector3d>& vertices, const std::vector<std::array<int, 3>>& triangles,
                   unsigned texture_seed);
  unsigned AddBox(const Eigen::Vector3d& center, const Eigen::Vector3d& size, unsigned texture_seed);
  /// The runway surface z = 0 over [x0, x1] x [y0, y1] on a `cell` grid, lowered to z = -depth
  /// inside the crater polygons (cell centres).
  unsigned AddRunway(double x0, double y0, double x1, double y1, double cell,
                     const std::vector<geometry::Ring>& craters, double depth, unsigned texture_seed);
  /// Builds the acceleration structure; call after adding geometry and before casting.
  void Commit();

  std::optional<RayHit> Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                             double max_range) const;
  /// Procedural texture value (gray 20..235) at a hit: per-geometry random stripes and blobs in
  /// world coordinates, so both cameras of a pair see the same surface pattern.
  float Texture(const RayHit& hit) const;

  /// A rectified pair from a left camera at `p_W` looking along +x of the body frame whose
  /// rotation is `R_WC` (camera x right, y down, z forward), the right camera `baseline` to its
  /// right. Pixels that see nothing get gray 0. 2 x 2 supersampling.
  std::pair<perception::GrayImage, perception::GrayImage> RenderStereo(const Eigen::Vector3d& p_W,
                                                                        const Eigen::Matrix3d& R_WC,
                                                                        const perception::StereoCamera& camera,
                                                                        int width, int height) const;
  /// An ultrasonic reading: the nearest hit among rays spread over the cone (max_range if none).
  double SonarRange(const Eigen::Vector3d& origin, const Eigen::Vector3d& axis, double half_angle,
                    double max_range) const;
  /// A sensor-skin sample (1D/1) of the arm at joint angles q with base pose X_WB: one ray along
  /// each enabled element's normal, its hit distance turned into a reflected amplitude through
  /// the skin's calibration (amplitude 0 when nothing lies within range). The arm itself is not
  /// part of the scene. An error for a bad joint vector.
  Result<std::vector<perception::SkinReadingSample>> ReadSkin(const perception::SensorSkin& skin,
                                                                      const geometry::SerialChain& chain,
                                                                      const Eigen::VectorXd& q,
                                                                      const Eigen::Isometry3d& X_WB) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cairn::sim
