// Cairn's point-cloud insertion: OctoMap's computeUpdate + updateNode with the same resulting
// tree, computed on two threads into one shared hash set and applied in one sorted pass.
#include "detail/ray_keys.h"

#include <sys/mman.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdlib>
#include <iterator>
#include <memory>
#include <mutex>
#include <new>
#include <thread>
#include <tuple>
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

// Open-addressing set of packed keys (key + 1 stored, 0 = empty) that two threads insert into at
// once: a slot is claimed with one compare-and-swap, and a probe that finds its key only reads.
// Ray casting visits the voxels near the sensor again with every ray, so most inserts are such
// reads. One set for both threads holds every voxel once (two private sets held 1.6 times as
// many on scan.dat at 10 cm). Any capacity (not a power of two), so that growing by half keeps
// the table near its load limit; growing happens between phases, with no thread inserting.
class SharedKeySet {
 public:
  static constexpr double kMaxLoad = 0.6;

  explicit SharedKeySet(size_t capacity) : slots_(std::max<size_t>(capacity, 1024)) {}

  /// True when `key` was not in the set.
  bool Insert(uint64_t key) {
    const uint64_t v = key + 1;
    uint64_t* s = slots_.data();
    const size_t cap = slots_.size();
    size_t i = Slot(v, cap);
    for (;;) {
      uint64_t cur = __atomic_load_n(&s[i], __ATOMIC_RELAXED);
      if (cur == v) return false;
      if (cur == 0) {
        if (__atomic_compare_exchange_n(&s[i], &cur, v, false, __ATOMIC_RELAXED, __ATOMIC_RELAXED)) return true;
        if (cur == v) return false;  // the other thread stored the same key first
      }
      if (++i == cap) i = 0;
    }
  }
  size_t capacity() const { return slots_.size(); }

  /// Single-threaded: moves every key into a table `factor` times the size.
  void Grow(double factor) {
    ZeroedTable old(static_cast<size_t>(static_cast<double>(slots_.size()) * factor));
    std::swap(old, slots_);
    for (uint64_t v : old)
      if (v) Insert(v - 1);
  }
  /// The members converted by `f` (packed key -> Morton code), sorted; the set is emptied and
  /// its memory returned before the sort. With `threads` = 2 each thread takes half the table and
  /// sorts it, and the halves are merged (the extraction and the sort cost as much as the apply
  /// on one thread: 48 ms for scan.dat's 808 k voxels at 10 cm).
  template <typename F>
  std::vector<uint64_t> TakeSorted(size_t count, F f, unsigned threads) {
    const size_t cap = slots_.size();
    std::vector<uint64_t> part[2];
    auto extract = [&](unsigned t) {
      const size_t lo = cap * t / threads, hi = cap * (t + 1) / threads;
      part[t].reserve(count / threads + count / 16 + 16);
      for (size_t i = lo; i < hi; ++i)
        if (const uint64_t v = slots_.begin()[i]) part[t].push_back(f(v - 1));
    };
    if (threads == 2) {
      std::thread second(extract, 1u);
      extract(0);
      second.join();
    } else {
      extract(0);
    }
    slots_.Release();
    if (threads == 1) {
      RadixSort48(&part[0]);
      return std::move(part[0]);
    }
    std::thread second([&] { RadixSort48(&part[1]); });
    RadixSort48(&part[0]);
    second.join();
    std::vector<uint64_t> out;
    out.reserve(part[0].size() + part[1].size());
    std::merge(part[0].begin(), part[0].end(), part[1].begin(), part[1].end(), std::back_inserter(out));
    return out;
  }

 private:
  // Fibonacci hashing, then the 64-bit product's high word scaled onto [0, cap) (Lemire).
  static size_t Slot(uint64_t v, size_t cap) {
    const uint64_t h = v * 0x9E3779B97F4A7C15ULL;
    return static_cast<size_t>((static_cast<unsigned __int128>(h) * cap) >> 64);
  }
  ZeroedTable slots_;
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
  auto P = [](const Eigen::Vector3d& v) { return octomap::point3d(float(v.x()), float(v.y()), float(v.z())); };
  // The voxels the rays cross, counted with repeats, bound the set; the distinct ones are fewer
  // (scan.dat: 6.3 crossings per voxel at 10 cm, 2.6 at 5 cm). The table starts at a sixth of the
  // crossings and grows by half while over kMaxLoad. Each thread checks the load after every ray,
  // so the table must also take two longest rays beyond the limit.
  double crossed = 0, longest = 0;
  for (const auto& p_W : points) {
    const octomap::point3d d = P(p_W) - origin;
    const double len = d.norm(), scale = (maxrange < 0.0 || len <= maxrange) ? 1.0 : maxrange / len;
    crossed += scale * len / tree.getResolution() + 1;
    longest = std::max(longest, scale * (std::abs(d.x()) + std::abs(d.y()) + std::abs(d.z())) / tree.getResolution() + 3);
  }
  const double bound = (crossed + 2 * longest) / SharedKeySet::kMaxLoad;  // never needs to grow
  SharedKeySet free_set(static_cast<size_t>(std::min(bound, std::max(crossed / 6, 8 * longest) / SharedKeySet::kMaxLoad)));
  SharedKeySet occupied_set(static_cast<size_t>(n / SharedKeySet::kMaxLoad) + 1024);
  const size_t limit_margin = static_cast<size_t>(2 * longest);

  // Work is handed out in blocks of rays (clouds are often ordered by angle or range, so halves
  // would be unequal); a phase stops when the free set passes its load limit, it is grown, and the
  // rays not yet cast are handed out again.
  constexpr size_t kBlock = 256;
  std::mutex mu;
  std::vector<std::pair<size_t, size_t>> pending;
  size_t next_block = 0;
  auto take = [&](size_t* a, size_t* b) {
    std::lock_guard<std::mutex> lock(mu);
    if (!pending.empty()) {
      std::tie(*a, *b) = pending.back();
      pending.pop_back();
      return true;
    }
    if (next_block * kBlock >= n) return false;
    *a = next_block * kBlock;
    *b = std::min(n, *a + kBlock);
    ++next_block;
    return true;
  };
  std::atomic<size_t> free_count{0}, occupied_count{0};
  std::atomic<bool> full{false};
  auto work = [&]() {
    octomap::KeyRay ray;
    const size_t limit = static_cast<size_t>(SharedKeySet::kMaxLoad * double(free_set.capacity()));
    size_t a = 0, b = 0;
    while (!full.load(std::memory_order_relaxed) && take(&a, &b)) {
      for (size_t i = a; i < b; ++i) {
        size_t added = 0;
        const octomap::point3d p = P(points[i]);
        const bool within = maxrange < 0.0 || (p - origin).norm() <= maxrange;
        const octomap::point3d end = within ? p : origin + (p - origin).normalized() * float(maxrange);
        if (tree.computeRayKeys(origin, end, ray))
          for (const auto& k : ray) added += free_set.Insert(Pack(k));
        octomap::OcTreeKey key;
        if (within && tree.coordToKeyChecked(p, key) && occupied_set.Insert(Pack(key)))
          occupied_count.fetch_add(1, std::memory_order_relaxed);
        const size_t total = free_count.fetch_add(added, std::memory_order_relaxed) + added;
        if (total + limit_margin > limit || full.load(std::memory_order_relaxed)) {
          full.store(true, std::memory_order_relaxed);
          if (i + 1 < b) {
            std::lock_guard<std::mutex> lock(mu);
            pending.emplace_back(i + 1, b);
          }
          return;
        }
      }
    }
  };
  const unsigned threads = n > 2000 ? 2 : 1;
  for (;;) {
    full = false;
    if (threads == 2) {
      std::thread second(work);
      work();
      second.join();
    } else {
      work();
    }
    if (!full) break;
    free_set.Grow(1.5);
  }
  *occupied_out = occupied_set.TakeSorted(occupied_count, MortonOfPacked, 1);
  *free_out = free_set.TakeSorted(free_count, MortonOfPacked, threads);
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
