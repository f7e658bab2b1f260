#pragma once
// Inverse sensor models that turn single range readings into voxel updates of the world model:
// ultrasonic cones (Crane & Nease 2A/1; beam shape and poor range resolution, Wegerif et al. 1D/1)
// and infrared sensor-skin elements (1D/1 sensorCells).
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/geometry/serial_chain.h"

namespace cairn::perception {

struct ConeReading {
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_W = Eigen::Vector3d::UnitX();  // unit
  double range = 0;                                    // measured [m]
};

struct UltrasonicModel {
  double max_range = 7.5;         // 2A/1
  double half_angle = 0.19635;    // rad: 22.5 deg cones of a 16-sensor ring, 11.25 deg each side
  double range_resolution = 0.1;  // m: thickness of the occupied arc (1D/1: poor range resolution)
};

/// Voxel centres (at `voxel` spacing) the reading clears and marks: inside the cone closer than
/// range - h are free; the arc |d - range| <= h is occupied, h = max(resolution / 2, 0.87 voxel)
/// (a voxel's half-diagonal: every voxel the echo sphere crosses); a reading at or
/// beyond max_range only clears up to max_range.
void ConeUpdate(const ConeReading& r, const UltrasonicModel& m, double voxel, std::vector<Eigen::Vector3d>* free_W,
                std::vector<Eigen::Vector3d>* occupied_W);
Status ValidateCone(const ConeReading& r, const UltrasonicModel& m);

/// A sensor skin (1D/1): sensorCells addressed on a 32 x 32 grid (address = row * 32 + column,
/// 0..1022), each with up to 16 elements, each cell in one of 256 sets that can be disabled.
struct SkinElementSpec {
  int link = 1;                      // arm link it is mounted on (1..n)
  Eigen::Vector3d p_L = Eigen::Vector3d::Zero(), n_L = Eigen::Vector3d::UnitZ();  // link frame
};
struct SkinCellSpec {
  int address = 0;
  int set = 0;
  std::vector<SkinElementSpec> elements;  // <= 16
};
struct SkinCalibration {
  /// Reflected amplitude -> range, as (amplitude, range) pairs with amplitude decreasing as
  /// range grows; interpolated linearly, amplitudes below the last pair mean "nothing seen".
  std::vector<std::pair<double, double>> table = {{1.0, 0.0}, {0.5, 0.05}, {0.2, 0.12}, {0.08, 0.22}, {0.03, 0.35}};
  double max_range = 0.35;  // m (1993 sensorCells: 35 cm)
};
struct SkinReadingSample {
  int address = 0, element = 0;
  double amplitude = 0;
};

class SensorSkin {
 public:
  /// Validates addresses (0..1022, unique), element counts (<= 16), sets (0..255).
  static Result<SensorSkin> Create(std::vector<SkinCellSpec> cells, SkinCalibration calibration);
  void EnableSet(int set, bool enabled);
  int cells() const { return static_cast<int>(cells_.size()); }
  int elements() const;

  /// Calibrated range for an amplitude; nullopt when below the calibration (nothing seen).
  std::optional<double> Range(double amplitude) const;
  /// The inverse of Range: the amplitude a surface at `range` reflects (0 beyond the calibrated
  /// range). Simulated skins (Embree) use it to turn a ray-cast distance into a reading.
  double Amplitude(double range) const;
  double max_range() const { return calibration_.max_range; }

  struct Hit {
    int address, element, link;
    Eigen::Vector3d p_W, n_W;  // element position and direction
    double range;              // calibrated; max_range when nothing seen
    bool seen;
  };
  struct ElementRay {
    int address, element, link;
    Eigen::Vector3d p_W, n_W;
  };
  /// Every element of an enabled set, placed in the world through the arm's FK (X_WB: arm base).
  Result<std::vector<ElementRay>> ElementRays(const geometry::SerialChain& chain, const Eigen::VectorXd& q,
                                                     const Eigen::Isometry3d& X_WB) const;

  /// Readings + joint angles -> element rays in the world frame (through the arm's FK from the
  /// arm base pose X_WB). Readings of disabled sets are skipped; unknown addresses/elements and
  /// NaN amplitudes give an error and no hits.
  Result<std::vector<Hit>> Evaluate(const geometry::SerialChain& chain, const Eigen::VectorXd& q,
                                           const Eigen::Isometry3d& X_WB,
                                           const std::vector<SkinReadingSample>& readings) const;

 private:
  /// Element `k` of `cell` in the world frame (X_BF: the arm's frame poses), or an error
  /// when it is mounted on a link the arm does not have.
  Result<ElementRay> PlaceElement(const SkinCellSpec& cell, int k, int dof, const Eigen::Isometry3d& X_WB,
                                         const std::vector<Eigen::Isometry3d>& X_BF) const;

  std::vector<SkinCellSpec> cells_;
  SkinCalibration calibration_;
  std::vector<bool> set_enabled_ = std::vector<bool>(256, true);
  std::vector<int> index_ = std::vector<int>(1024, -1);
};

/// Voxel updates of skin hits: free along each element ray up to the range, occupied at the hit.
void SkinUpdate(const std::vector<SensorSkin::Hit>& hits, double voxel, std::vector<Eigen::Vector3d>* free_W,
                std::vector<Eigen::Vector3d>* occupied_W);

}  // namespace cairn::perception
