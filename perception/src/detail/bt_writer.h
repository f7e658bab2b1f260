#pragma once
// Internal to the world model (includes OctoMap): OctoMap's .bt stream written from a tree left
// as it is.
#include <octomap/OcTree.h>

#include <string>

namespace cairn::perception::detail {

/// The bytes OctoMap's writeBinary gives — toMaxLikelihood, prune, writeBinaryConst — without
/// converting or copying `tree`: the conversion and pruning are worked out on the fly. OctoMap
/// needs a copy of the whole tree to write a const map (168 MB at 5 cm for scan.dat).
std::string MaxLikelihoodBinary(const octomap::OcTree& tree);

}  // namespace cairn::perception::detail
