#pragma once
// Picture of a Stewart platform in a pose (oblique projection), violated legs in red, as PNG+SVG.
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/geometry/stewart.h"

namespace cairn::render {

Status RenderPlatform(const geometry::StewartPlatform& platform, const geometry::PlatformPose& pose,
                    const std::vector<geometry::ConstraintViolation>& violations,
                    const std::string& stem);

}  // namespace cairn::render
