#pragma once
// Arms used in the papers' examples and the demos. Link lengths the papers do not give are
// documented guesses (docs/arms.md).
#include <string>
#include <optional>

#include "cairn/geometry/serial_chain.h"

namespace cairn::geometry {

/// 1D/1's PUMA 600 "configured planar": joints 2, 3, 5 parallel plus a short tool link; a planar
/// 3R with a = 0.432, 0.432, 0.15 m (PUMA upper arm and forearm, 1D/1's added link). Capsule
/// radii 0.05, 0.04, 0.03 m.
SerialChain Puma600Planar();

/// A 7-DOF arm of the Robotics Research 1207 class (1D/1): shoulder-elbow-wrist with
/// alternating +-90 deg twists, d = 0.35, 0, 0.45, 0, 0.45, 0, 0.12 m; limits +-170 deg.
SerialChain RoboticsResearch1207();

/// 2B/3's Stanford arm (d1 = 0.412, d2 = 0.154, d6 = 0.263 m; joint 3 prismatic).
SerialChain StanfordArm();

/// The PUMA 560 of Allen et al. 1991 (standard DH as in Corke's toolbox: a2 = 0.4318,
/// a3 = 0.0203, d3 = 0.15005, d4 = 0.4318 m), with its joint limits.
SerialChain Puma560();

/// By name: "puma600_planar", "rr1207", "stanford", "puma560".
std::optional<SerialChain> ArmPreset(const std::string& name);

}  // namespace cairn::geometry
