#pragma once
// Internal: the `chain` object of the arm queries, shared with predict_intercept's arm.
#include <nlohmann/json.hpp>

#include "cairn/services/arm_messages.h"

namespace cairn::services::detail {

/// Throws JsonError on malformed input (validation of values happens in ResolveArmChain).
ArmChainMsg ParseArmChain(const nlohmann::json& j);

}  // namespace cairn::services::detail
