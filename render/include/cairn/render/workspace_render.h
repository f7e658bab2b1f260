#pragma once
// Files for a Stewart workspace grid: PNG slices (cairo) and an OctoMap .bt (octovis opens it).
#include <string>

#include "cairn/common/result.h"
#include "cairn/geometry/stewart_workspace.h"

namespace cairn::render {

/// Writes `stem`_xy.png (slice through the fullest z layer), `stem`_xz.png (the middle y row) and
/// `stem`.bt (reachable cells occupied); an Error names what could not be written.
Status WriteWorkspaceFiles(const geometry::WorkspaceGrid& grid, const std::string& stem);

}  // namespace cairn::render
