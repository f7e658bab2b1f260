#pragma once
// Point clouds on disk: PCD (ASCII or binary, fields x y z first), PLY (ASCII or binary little
// endian, float/double x y z), and text with one "x y z" per line (.xyz, .txt, .dat); any of them
// bzip2-compressed (.bz2, through bzcat). Writing: PCD (binary) and PLY (binary).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "cairn/common/result.h"

namespace cairn::perception {

Result<std::vector<Eigen::Vector3d>> ReadPointCloud(const std::string& path);
Status WritePcd(const std::vector<Eigen::Vector3d>& points, const std::string& path);
Status WritePly(const std::vector<Eigen::Vector3d>& points, const std::string& path);

/// One scan of an OctoMap ScanGraph in the world frame, as graph2tree inserts it: the node's scan
/// transformed by its pose, the sensor at the pose.
struct GraphScan {
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> points_W;
};
/// Every scan of an OctoMap binary ScanGraph (.graph); a truncated or inflated file is an error
/// naming it (checked before OctoMap's reader, which asserts). Implemented with the tree code.
Result<std::vector<GraphScan>> ReadScanGraph(const std::string& path);

}  // namespace cairn::perception
