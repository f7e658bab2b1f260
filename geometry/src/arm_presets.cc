#include "cairn/geometry/arm_presets.h"

#include <cmath>

namespace cairn::geometry {

namespace {
constexpr double k90 = M_PI / 2;
constexpr double kDeg = M_PI / 180;
}  // namespace

SerialChain Puma600Planar() {
  SerialChain c;
  c.joints = {{JointType::kRevolute, 0, 0, 0.432, 0},
              {JointType::kRevolute, 0, 0, 0.432, 0},
              {JointType::kRevolute, 0, 0, 0.15, 0}};
  c.limits = {{-170 * kDeg, 170 * kDeg}, {-170 * kDeg, 170 * kDeg}, {-170 * kDeg, 170 * kDeg}};
  c.capsules = {{0.05}, {0.04}, {0.03}};
  return c;
}

SerialChain RoboticsResearch1207() {
  SerialChain c;
  const double d[7] = {0.35, 0, 0.45, 0, 0.45, 0, 0.12};
  const double alpha[7] = {-k90, k90, -k90, k90, -k90, k90, 0};
  for (int i = 0; i < 7; ++i) {
    c.joints.push_back({JointType::kRevolute, d[i], 0, 0, alpha[i]});
    c.limits.push_back({-170 * kDeg, 170 * kDeg});
    c.capsules.push_back({i < 4 ? 0.06 : 0.045});
  }
  return c;
}

SerialChain StanfordArm() {
  SerialChain c;
  c.joints = {{JointType::kRevolute, 0.412, 0, 0, -k90}, {JointType::kRevolute, 0.154, 0, 0, k90},
              {JointType::kPrismatic, 0, -k90, 0, 0},    {JointType::kRevolute, 0, 0, 0, -k90},
              {JointType::kRevolute, 0, 0, 0, k90},      {JointType::kRevolute, 0.263, 0, 0, 0}};
  return c;
}

SerialChain Puma560() {
  SerialChain c;
  c.joints = {{JointType::kRevolute, 0, 0, 0, k90},           {JointType::kRevolute, 0, 0, 0.4318, 0},
              {JointType::kRevolute, 0.15005, 0, 0.0203, -k90}, {JointType::kRevolute, 0.4318, 0, 0, k90},
              {JointType::kRevolute, 0, 0, 0, -k90},           {JointType::kRevolute, 0, 0, 0, 0}};
  c.limits = {{-160 * kDeg, 160 * kDeg}, {-225 * kDeg, 45 * kDeg}, {-45 * kDeg, 225 * kDeg},
              {-110 * kDeg, 170 * kDeg}, {-100 * kDeg, 100 * kDeg}, {-266 * kDeg, 266 * kDeg}};
  c.capsules = {{0.1}, {0.08}, {0.06}, {0.05}, {0.04}, {0.03}};
  return c;
}

std::optional<SerialChain> ArmPreset(const std::string& name) {
  if (name == "puma560") return Puma560();
  if (name == "puma600_planar") return Puma600Planar();
  if (name == "rr1207") return RoboticsResearch1207();
  if (name == "stanford") return StanfordArm();
  return std::nullopt;
}

}  // namespace cairn::geometry
