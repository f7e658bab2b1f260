// IDL <-> message conversions for the Stewart-platform queries.
#include <string>

#include "cairn/services/detail/idl_conversions.h"

namespace cairn::services::detail {

// The platform's scalar limits, named alike in StewartPlatform and proto::StewartPlatformSpec.
#define CAIRN_PLATFORM_LIMITS(X) \
  X(leg_min) X(leg_max) X(base_joint_max) X(plate_joint_max) X(leg_diameter) X(interference_clearance)

proto::StewartPlatformSpec ToIdl(const StewartPlatformMsg& m) {
  proto::StewartPlatformSpec s;
  s.preset(m.preset);
  if (!m.preset.empty()) return s;
  for (int i = 0; i < 6; ++i) {
    s.base().push_back(ToIdl(m.platform.p_BBi[i]));
    s.plate().push_back(ToIdl(m.platform.p_PPi[i]));
  }
#define CAIRN_PUT_LIMIT(name) s.name(m.platform.name);
  CAIRN_PLATFORM_LIMITS(CAIRN_PUT_LIMIT)
#undef CAIRN_PUT_LIMIT
  return s;
}

// A spec that cannot be resolved yields a platform that fails ValidatePlatform, so the handler
// answers INVALID_REQUEST with a message rather than the service guessing.
StewartPlatformMsg FromIdl(const proto::StewartPlatformSpec& s) {
  StewartPlatformMsg m;
  m.preset = s.preset();
  if (!m.preset.empty()) {
    if (auto p = geometry::PlatformPreset(m.preset)) m.platform = *p;
    else m.platform.leg_min = m.platform.leg_max = -1;  // invalid: unknown preset
    return m;
  }
  auto& p = m.platform;
  p.name = "custom";
  if (s.base().size() != 6 || s.plate().size() != 6) {
    p.leg_min = p.leg_max = -1;
    return m;
  }
  for (int i = 0; i < 6; ++i) {
    p.p_BBi[i] = FromIdl(s.base()[i]);
    p.p_PPi[i] = FromIdl(s.plate()[i]);
    p.base_axis_B[i] = Eigen::Vector3d::UnitZ();
    p.plate_axis_P[i] = -Eigen::Vector3d::UnitZ();
  }
#define CAIRN_GET_LIMIT(name) p.name = s.name();
  CAIRN_PLATFORM_LIMITS(CAIRN_GET_LIMIT)
#undef CAIRN_GET_LIMIT
  return m;
}


proto::StewartWorkspaceReply ToIdl(const StewartWorkspaceReplyMsg& m) {
  proto::StewartWorkspaceReply r;
  ReplyHeaderToIdl(m, &r);
  r.volume(m.grid.volume);
  r.reachable_cells(m.grid.count);
  r.cells({m.grid.nx, m.grid.ny, m.grid.nz});
  r.resolution(m.grid.resolution);
  r.box_min(ToIdl(m.grid.min_corner));
  r.box_max(ToIdl(m.grid.max_corner));
  r.has_orientation_range(m.orientation_range.has_value());
  if (m.orientation_range) {
    r.feasible_at_zero(m.orientation_range->feasible_at_zero);
    r.orientation_min(ToIdl(m.orientation_range->min_angle));
    r.orientation_max(ToIdl(m.orientation_range->max_angle));
  }
  return r;
}

StewartWorkspaceReplyMsg FromIdl(const proto::StewartWorkspaceReply& r) {
  StewartWorkspaceReplyMsg m;
  ReplyHeaderFromIdl(r, &m);
  m.grid.volume = r.volume();
  m.grid.count = r.reachable_cells();
  if (r.cells().size() == 3) {
    m.grid.nx = r.cells()[0];
    m.grid.ny = r.cells()[1];
    m.grid.nz = r.cells()[2];
  }
  m.grid.resolution = r.resolution();
  m.grid.min_corner = FromIdl(r.box_min());
  m.grid.max_corner = FromIdl(r.box_max());
  if (r.has_orientation_range()) {
    geometry::OrientationRange o;
    o.feasible_at_zero = r.feasible_at_zero();
    o.min_angle = FromIdl(r.orientation_min());
    o.max_angle = FromIdl(r.orientation_max());
    m.orientation_range = o;
  }
  return m;
}

}  // namespace cairn::services::detail
