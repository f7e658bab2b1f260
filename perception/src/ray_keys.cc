// Cairn's point-cloud insertion: OctoMap's computeUpdate + updateNode with the same resulting
// tree, computed on two threads and applied in one sorted pass.
#include "detail/ray_keys.h"

#include <sys/mman.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <iterator>
#include <memory>
#include <new>
#include <thread>
#include <utility>

namespace cairn::perception::detail {
namespace {

// LSD radix sort of 48-bit codes in passes of 12 bits, skipping a pass whose digit is the same for
// every code (the high digits of a local scan's Morton codes usually are).
void RadixSort48(std::vector<uint64_t>* v) {
  constexpr int kBits = 12;
  constexpr size_t kBuckets = size_t(1) << kBits;
  const size_t n = v->size();
  std::unique_ptr<uint64_t[]> buffer;  // not zero-filled: every pass writes all of it
  uint64_t* from = v->data();
  uint64_t* to = nullptr;
  std::vector<size_t> count(kBuckets);
  for (int shift = 0; shift < 48; shift += kBits) {
    std::fill(count.begin(), count.end(), 0);
    for (size_t i = 0; i < n; ++i) ++count[(from[i] >> shift) & (kBuckets - 1)];
    if (n == 0 || count[(from[0] >> shift) & (kBuckets - 1)] == n) continue;
    size_t sum = 0;
    for (auto& c : count) {
      const size_t k = c;
      c = sum;
      sum += k;
    }
    if (!buffer) buffer.reset(new uint64_t[n]);  // allocated by the first pass that moves anything
    if (!to) to = buffer.get();
    for (size_t i = 0; i < n; ++i) to[count[(from[i] >> shift) & (kBuckets - 1)]++] = from[i];
    std::swap(from, to);
  }
  if (from != v->data()) std::copy(from, from + n, v->data());
}

// Zero-filled memory for the hash table below, from mmap with transparent huge pages requested
// (Debian's default THP mode is "madvise"): the table is probed at random, and with 4 KiB pages
// nearly every probe of a large table also misses the TLB.
class ZeroedTable {
 public:
  ZeroedTable() = default;
  explicit ZeroedTable(size_t n) : size_(n) {
    const size_t bytes = n * sizeof(uint64_t);
    if (bytes < kHugeFrom) {  // small clouds: a 2 MiB mapping per scan would cost more than it saves
      data_ = static_cast<uint64_t*>(std::calloc(n, sizeof(uint64_t)));
      if (!data_) throw std::bad_alloc();
      return;
    }
    bytes_ = RoundUp(bytes);
    void* p = mmap(nullptr, bytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    madvise(p, bytes_, MADV_HUGEPAGE);  // advisory: without THP it is a plain mapping
    data_ = static_cast<uint64_t*>(p);
  }
  ~ZeroedTable() { Release(); }
  ZeroedTable(ZeroedTable&& o) noexcept { *this = std::move(o); }
  ZeroedTable& operator=(ZeroedTable&& o) noexcept {
    std::swap(data_, o.data_);
    std::swap(size_, o.size_);
    std::swap(bytes_, o.bytes_);
    return *this;
  }
  void Release() {
    if (!data_) return;
    if (bytes_) munmap(data_, bytes_);
    else std::free(data_);
    data_ = nullptr;
    size_ = bytes_ = 0;
  }
  uint64_t* data() { return data_; }
  size_t size() const { return size_; }
  const uint64_t* begin() const { return data_; }
  const uint64_t* end() const { return data_ + size_; }

 private:
  static constexpr size_t kHugeFrom = size_t(4) << 20;
  static size_t RoundUp(size_t b) {
    constexpr size_t kHuge = size_t(2) << 20;
    return (b + kHuge - 1) / kHuge * kHuge;
  }
  uint64_t* data_ = nullptr;
  size_t size_ = 0, bytes_ = 0;
};

// Open-addressing set of packed keys (key + 1 stored, 0 = empty), one per thread: ray casting
// visits the voxels near the sensor again with every ray, so duplicates are dropped before any
// sorting. Any capacity (not a power of two), so that the table can be sized near its load limit;
// it doubles when over kMaxLoad. (A set shared by both threads, compare-and-swap on new slots,
// held each voxel once but cast the rays 1.5 times slower: every probe of a half-full shared
// table is a cache miss, and the private tables are smaller each.)
class KeySet {
 public:
  static constexpr double kMaxLoad = 0.6;

  explicit KeySet(size_t expected)
      : slots_(std::max<size_t>(static_cast<size_t>(static_cast<double>(expected) / kMaxLoad), 1024)) {
    limit_ = static_cast<size_t>(kMaxLoad * static_cast<double>(slots_.size()));
  }
  void Insert(uint64_t key) {
    if (InsertInto(slots_.data(), slots_.size(), key + 1) && ++size_ > limit_) Grow();
  }

  /// The members converted by `f` (packed key -> Morton code), sorted; the table is returned
  /// before the sort, so that it and the sort's buffer never coexist.
  template <typename F>
  std::vector<uint64_t> TakeSorted(F f) {
    std::vector<uint64_t> out;
    out.reserve(size_);
    for (uint64_t v : slots_)
      if (v) out.push_back(f(v - 1));
    slots_.Release();
    RadixSort48(&out);
    return out;
  }

 private:
  static bool InsertInto(uint64_t* s, size_t cap, uint64_t v) {
    // Fibonacci hashing, then the 64-bit product's high word scaled onto [0, cap) (Lemire).
    const uint64_t h = v * 0x9E3779B97F4A7C15ULL;
    size_t i = static_cast<size_t>((static_cast<unsigned __int128>(h) * cap) >> 64);
    while (s[i] != 0) {
      if (s[i] == v) return false;
      if (++i == cap) i = 0;
    }
    s[i] = v;
    return true;
  }
  void Grow() {
    ZeroedTable old(slots_.size() * 2);
    std::swap(old, slots_);
    limit_ = static_cast<size_t>(kMaxLoad * static_cast<double>(slots_.size()));
    for (uint64_t v : old)
      if (v) InsertInto(slots_.data(), slots_.size(), v);
  }
  ZeroedTable slots_;
  size_t size_ = 0, limit_ = 0;
};

uint64_t Pack(const octomap::OcTreeKey& k) { return uint64_t(k[0]) | (uint64_t(k[1]) << 16) | (uint64_t(k[2]) << 32); }
uint64_t MortonOfPacked(uint64_t p) {
  return Spread(p & 0xffff) | (Spread((p >> 16) & 0xffff) << 1) | (Spread((p >> 32) & 0xffff) << 2);
}

// Removes from the sorted `a` every member of the sorted `b`, in place.
void SubtractSorted(std::vector<uint64_t>* a, const std::vector<uint64_t>& b) {
  auto out = a->begin();
  auto j = b.begin();
  for (auto it = a->begin(); it != a->end(); ++it) {
    while (j != b.end() && *j < *it) ++j;
    if (j != b.end() && *j == *it) continue;
    *out++ = *it;
  }
  a->erase(out, a->end());
}

}  // namespace

void ComputeUpdateSorted(const octomap::OcTree& tree, const std::vector<Eigen::Vector3d>& points,
                         const octomap::point3d& origin, double maxrange, std::vector<uint64_t>* free_out,
                         std::vector<uint64_t>* occupied_out) {
  const size_t n = points.size();
  const unsigned threads = n > 2000 ? 2 : 1;
  // Blocks of points dealt alternately to the threads: clouds are often ordered by angle or
  // range, so a contiguous half can hold most of the ray length (scan.dat's first half does).
  constexpr size_t kBlock = 256;
  std::vector<uint64_t> free[2], occupied[2];
  auto work = [&](unsigned t) {
    // Each set starts at the voxels this thread's rays cross over 2.5: scan.dat crosses each
    // distinct voxel 3.9 times per thread at 10 cm (no growth) and 1.9 times at 5 cm (one).
    double crossed = 0;
    for (size_t b = t * kBlock; b < n; b += threads * kBlock)
      for (size_t i = b; i < std::min(n, b + kBlock); ++i) {
        const double len = (P(points[i]) - origin).norm();
        crossed += (maxrange < 0.0 ? len : std::min(len, maxrange)) / tree.getResolution() + 1;
      }
    KeySet free_set(static_cast<size_t>(crossed / 2.5)), occupied_set(n / threads + kBlock);
    octomap::KeyRay ray;
    for (size_t b = t * kBlock; b < n; b += threads * kBlock)
      for (size_t i = b; i < std::min(n, b + kBlock); ++i) {
        const octomap::point3d p = P(points[i]);
        const bool within = maxrange < 0.0 || (p - origin).norm() <= maxrange;
        const octomap::point3d end = within ? p : origin + (p - origin).normalized() * float(maxrange);
        if (tree.computeRayKeys(origin, end, ray))
          for (const auto& k : ray) free_set.Insert(Pack(k));
        octomap::OcTreeKey key;
        if (within && tree.coordToKeyChecked(p, key)) occupied_set.Insert(Pack(key));
      }
    free[t] = free_set.TakeSorted(MortonOfPacked);
    occupied[t] = occupied_set.TakeSorted(MortonOfPacked);
  };
  if (threads == 2) {
    std::thread second(work, 1u);
    work(0);
    second.join();
  } else {
    work(0);
  }
  auto merge = [threads](std::vector<uint64_t>* parts, std::vector<uint64_t>* out) {
    if (threads == 1) {
      *out = std::move(parts[0]);
      return;
    }
    out->clear();
    out->reserve(parts[0].size() + parts[1].size());
    std::set_union(parts[0].begin(), parts[0].end(), parts[1].begin(), parts[1].end(), std::back_inserter(*out));
    std::vector<uint64_t>().swap(parts[0]);
    std::vector<uint64_t>().swap(parts[1]);
  };
  merge(occupied, occupied_out);
  merge(free, free_out);
  SubtractSorted(free_out, *occupied_out);  // occupied wins
}

void ApplySorted(octomap::OcTree& t, const std::vector<uint64_t>& free, const std::vector<uint64_t>& occupied,
                 std::unordered_map<uint64_t, bool>* changes) {
  constexpr int D = 16;
  std::array<octomap::OcTreeNode*, D + 1> path{};
  std::array<bool, D + 1> fresh{};  // node created during the current descent
  const float miss = t.getProbMissLog(), hit = t.getProbHitLog();
  // Leaving the subtrees of path[from..D-1]: OctoMap's updateNodeRecurs on its way back up prunes
  // a collapsible node and otherwise sets it to the maximum of its children. The root is never
  // pruned (its eight children would be 3 km cubes).
  int open = D - 1;  // the deepest inner node of the current path
  auto close = [&](int from) {
    for (int d = open; d >= from; --d) {
      if (d > 0 && t.isNodeCollapsible(path[d])) t.pruneNode(path[d]);
      else path[d]->updateOccupancyChildren();
    }
  };
  size_t i = 0, j = 0;
  uint64_t prev = 0;
  bool have_prev = false;
  while (i < free.size() || j < occupied.size()) {
    const bool occ = j < occupied.size() && (i == free.size() || occupied[j] < free[i]);
    const uint64_t c = occ ? occupied[j++] : free[i++];
    if (!t.getRoot()) {  // only updateNode can create the root
      t.updateNode(Key(c), occ, true);
      if (changes) (*changes)[c] = true;
      path[0] = t.getRoot();
      for (int d = 0; d < D; ++d) path[d + 1] = t.getNodeChild(path[d], static_cast<unsigned>((c >> (3 * (D - 1 - d))) & 7));
      prev = c;
      have_prev = true;
      continue;
    }
    int d0 = 0;
    if (have_prev) {
      const uint64_t diff = c ^ prev;
      if (diff == 0) continue;
      d0 = D - 1 - (63 - __builtin_clzll(diff)) / 3;  // levels 0..d0 of the path are shared
      close(d0 + 1);
    } else {
      path[0] = t.getRoot();
    }
    std::fill(fresh.begin() + d0 + 1, fresh.end(), false);
    int depth = D;  // of the leaf this code updates
    for (int d = d0; d < D; ++d) {
      octomap::OcTreeNode* node = path[d];
      const unsigned idx = static_cast<unsigned>((c >> (3 * (D - 1 - d))) & 7);
      if (!t.nodeChildExists(node, idx)) {
        if (!t.nodeHasChildren(node) && !fresh[d] && node != t.getRoot()) {
          t.expandNode(node);  // a pruned leaf: its children take its value
        } else {
          t.createNodeChild(node, idx);
          fresh[d + 1] = true;
        }
      }
      path[d + 1] = t.getNodeChild(node, idx);
      // A whole block: when the update holds every voxel of the child's subtree (this code starts
      // it and the list holds the block's last code: the lists are sorted, unique and disjoint)
      // and the child is a leaf, OctoMap would expand it, give every voxel the same update and
      // prune the block back into one leaf of the updated value. Done directly: no node is made
      // and freed for it. (Not with change detection, which reports voxels one by one.)
      if (!changes && d + 1 < D && !t.nodeHasChildren(path[d + 1])) {
        const uint64_t span = uint64_t{1} << (3 * (D - 1 - d));
        const std::vector<uint64_t>& list = occ ? occupied : free;
        size_t& next = occ ? j : i;  // one past c
        if ((c & (span - 1)) == 0 && next - 1 + span - 1 < list.size() && list[next - 1 + span - 1] == c + span - 1) {
          next += span - 1;
          depth = d + 1;
          break;
        }
      }
    }
    open = depth - 1;
    octomap::OcTreeNode* leaf = path[depth];
    const bool before = t.isNodeOccupied(leaf);
    t.updateNodeLogOdds(leaf, occ ? hit : miss);
    if (!changes) {
    } else if (fresh[D]) {
      (*changes)[c] = true;
    } else if (before != t.isNodeOccupied(leaf)) {
      auto it = changes->find(c);
      if (it == changes->end()) (*changes)[c] = false;
      else if (!it->second) changes->erase(it);
    }
    prev = c | ((uint64_t{1} << (3 * (D - depth))) - 1);  // the block's last code
    have_prev = true;
  }
  if (have_prev) close(0);
}

namespace {
// OctoMap's prune() stops at the first level where it prunes nothing, so what it leaves depends
// on the rest of the tree; its updateNode (lazy_eval = false, graph2tree's path) keeps the tree
// fully pruned. A fully pruned tree is a function of its voxels alone — the same whether built in
// one piece or as tiles merged later (build-map --mpi).
void PruneFullyBelow(octomap::OcTree& t, octomap::OcTreeNode* node, int depth) {
  if (!t.nodeHasChildren(node)) return;
  for (unsigned i = 0; i < 8; ++i)
    if (t.nodeChildExists(node, i)) PruneFullyBelow(t, t.getNodeChild(node, i), depth + 1);
  if (depth > 0 && t.isNodeCollapsible(node)) t.pruneNode(node);
}
}  // namespace

void PruneFully(octomap::OcTree& t) {
  if (t.getRoot()) PruneFullyBelow(t, t.getRoot(), 0);
}

}  // namespace cairn::perception::detail
