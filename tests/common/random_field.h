#pragma once
// The seeded crater fields of sim/ (cairn/sim/crater_field.h, header only) under the names the
// tests use.
#include "cairn/sim/crater_field.h"

namespace cairn::testing {
using geometry::Ring;
using geometry::Vec2;
using sim::RandomCraterField;
using sim::StarPolygon;
}  // namespace cairn::testing
