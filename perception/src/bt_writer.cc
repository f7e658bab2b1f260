// OctoMap's .bt writer (AbstractOccupancyOcTree::writeBinary) emulated on an untouched tree.
//
// writeBinary first sets every node to the clamping bound of its occupancy class
// (toMaxLikelihood), then prunes: for depth 15, 14, ... 1 it collapses every node whose eight
// children exist, are leaves and are equal, and it stops after the first depth where it collapsed
// nothing. After the conversion two leaves are equal exactly when their classes are. So a node
// collapses when its subtree is complete and of one class ("uniform"), at a depth the loop reaches:
// deeper than the first depth (from 15 upwards) that holds no uniform inner node. One walk counts
// the uniform inner nodes per depth, a second writes the stream.
#include "detail/bt_writer.h"

#include <array>
#include <sstream>
#include <vector>

namespace cairn::perception::detail {
namespace {

constexpr int kFree = 0, kOccupied = 1, kMixed = -1;
constexpr int kDepth = 16;

// The class of a complete, single-class subtree below an inner node, or kMixed; counts such inner
// nodes per depth.
int CountUniform(const octomap::OcTree& t, const octomap::OcTreeNode* node, int depth, std::array<size_t, kDepth + 1>* count) {
  int cls = kMixed;
  bool uniform = true;
  for (unsigned i = 0; i < 8; ++i) {
    if (!t.nodeChildExists(node, i)) {
      uniform = false;
      continue;
    }
    const octomap::OcTreeNode* child = t.getNodeChild(node, i);
    const int c = t.nodeHasChildren(child) ? CountUniform(t, child, depth + 1, count)
                                           : (t.isNodeOccupied(child) ? kOccupied : kFree);
    if (c == kMixed || (i > 0 && c != cls)) uniform = false;
    cls = c;
  }
  if (!uniform) return kMixed;
  ++(*count)[depth];
  return cls;
}

struct Writer {
  const octomap::OcTree& t;
  int stop;  // nodes at depths > stop collapse when uniform
  std::string data;
  size_t nodes = 0;

  // Appends `node`'s two bytes and its inner children's streams; returns its class if the prune
  // collapses it (its bytes are then dropped by the caller), else kMixed.
  int Write(const octomap::OcTreeNode* node, int depth) {
    const size_t at = data.size();
    data.append(2, '\0');
    unsigned bits = 0;  // child i: bits 2i, 2i+1 = (1,0) free leaf, (0,1) occupied leaf, (1,1) inner
    int cls = kMixed;
    bool uniform = true;
    size_t written = 0;  // nodes below this one that stay in the stream
    for (unsigned i = 0; i < 8; ++i) {
      if (!t.nodeChildExists(node, i)) {
        uniform = false;
        continue;
      }
      const octomap::OcTreeNode* child = t.getNodeChild(node, i);
      int c;
      if (!t.nodeHasChildren(child)) {
        c = t.isNodeOccupied(child) ? kOccupied : kFree;
      } else {
        const size_t before = data.size(), nodes_before = nodes;
        c = Write(child, depth + 1);
        if (c != kMixed) {  // collapsed: a leaf of its class, its stream and nodes dropped
          data.resize(before);
          nodes = nodes_before;
        }
      }
      ++written;
      bits |= (c == kMixed ? 3u : (c == kOccupied ? 2u : 1u)) << (2 * i);
      if (c == kMixed || (i > 0 && c != cls)) uniform = false;
      cls = c;
    }
    data[at] = static_cast<char>(bits & 0xff);
    data[at + 1] = static_cast<char>(bits >> 8);
    nodes += written;
    return (uniform && depth > stop && depth > 0) ? cls : kMixed;
  }
};

}  // namespace

std::string MaxLikelihoodBinary(const octomap::OcTree& t) {
  const octomap::OcTreeNode* root = t.getRoot();
  int stop = 0;
  if (root && t.nodeHasChildren(root)) {
    std::array<size_t, kDepth + 1> count{};
    CountUniform(t, root, 0, &count);
    for (int d = kDepth - 1; d > 0; --d)
      if (count[d] == 0) {
        stop = d;
        break;
      }
  }
  Writer w{t, stop, {}, 0};
  if (root) {
    w.nodes = 1;
    if (t.nodeHasChildren(root)) w.Write(root, 0);
    else w.data.assign(2, '\0');
  }
  // writeBinaryConst's header, byte for byte.
  std::ostringstream s;
  s << "# Octomap OcTree binary file\n# (feel free to add / change comments, but leave the first line as it is!)\n#\n";
  s << "id " << t.getTreeType() << std::endl;
  s << "size " << w.nodes << std::endl;
  s << "res " << t.getResolution() << std::endl;
  s << "data" << std::endl;
  s.write(w.data.data(), static_cast<std::streamsize>(w.data.size()));
  return s.str();
}

}  // namespace cairn::perception::detail
