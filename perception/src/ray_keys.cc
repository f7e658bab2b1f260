// Cairn's point-cloud insertion: OctoMap's computeUpdate + updateNode with the same resulting
// tree, computed on two threads and applied in one sorted pass.
#include "detail/ray_keys.h"

#include <sys/mman.h>

#include <algorithm>
#include <exception>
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

// The free voxels of one insertion as bits of a box of keys: a ray near the sensor crosses the
// voxels every other ray crosses, and setting a bit is cheaper than probing a hash set. The box
// is stored in bricks of 4 x 4 x 4 voxels, one 64-bit word each, its bits in Morton order, so
// that the set comes out already sorted: walking the bricks in Morton order (a descent through
// the aligned cubes that meet the box) and each word's bits upwards gives the codes in order —
// no sort, no sort buffer, no merging of parts; the codes' vector is the only memory it writes
// (in a fresh process every page written is a page fault, which in this VM costs more than
// sorting did). One bitmap per thread, united when read: with one shared bitmap every bit one
// thread set cost the other a cache miss on its next read of that line, and two threads took as
// long as one. A key outside the box (a DDA that rounds one voxel past its end) is refused and
// kept apart by the caller.
class DenseKeySet {
 public:
  /// Keys lo .. lo + extent - 1 per axis.
  DenseKeySet(const octomap::OcTreeKey& lo, const std::array<size_t, 3>& extent, unsigned parts) {
    for (int a = 0; a < 3; ++a) {
      lo_[a] = lo[a];
      n_[a] = extent[a];
      brick0_[a] = lo[a] >> 2;
      bricks_[a] = Bricks(lo[a], extent[a]);
    }
    for (unsigned p = 0; p < parts; ++p) parts_.emplace_back(bricks_[0] * bricks_[1] * bricks_[2]);
  }
  /// One part's size.
  static size_t Bytes(const octomap::OcTreeKey& lo, const std::array<size_t, 3>& extent) {
    return Bricks(lo[0], extent[0]) * Bricks(lo[1], extent[1]) * Bricks(lo[2], extent[2]) * sizeof(uint64_t);
  }
  /// Sets keys' bits in one part; a value, so that a ray-casting loop keeps the box in registers.
  struct Inserter {
    uint64_t* words;
    size_t lx, ly, lz, nx, ny, nz;  // the box
    size_t ox, oy, oz;              // its low corner within its first brick (lo % 4)
    size_t bx, by;                  // bricks along x, y
    /// `packed`: PackKey. False for a key outside the box.
    bool Insert(uint64_t packed) const {
      // Unsigned differences: a key below the box wraps to a large number and fails the test too.
      const size_t x = (packed & 0xffff) - lx, y = ((packed >> 21) & 0xffff) - ly, z = ((packed >> 42) & 0xffff) - lz;
      if (x >= nx || y >= ny || z >= nz) return false;
      const size_t rx = x + ox, ry = y + oy, rz = z + oz;
      words[((rz >> 2) * by + (ry >> 2)) * bx + (rx >> 2)] |= uint64_t{1} << kBrickBit[(rx & 3) | (ry & 3) << 2 | (rz & 3) << 4];
      return true;
    }
  };
  Inserter MakeInserter(unsigned part) {
    return {parts_[part].data(), lo_[0],        lo_[1],        lo_[2],     n_[0],     n_[1], n_[2],
            lo_[0] & 3,          lo_[1] & 3,    lo_[2] & 3,    bricks_[0], bricks_[1]};
  }
  /// Morton codes of the bits set in any part, sorted.
  std::vector<uint64_t> SortedCodes() const {
    size_t count = 0;
    for (size_t i = 0; i < parts_[0].size(); ++i) count += static_cast<size_t>(__builtin_popcountll(Word(i)));
    std::vector<uint64_t> out;
    out.reserve(count);
    Emit(14, 0, 0, 0, &out);  // keys are 16 bits: bricks 14
    return out;
  }

 private:
  // Bit of a voxel within its brick: its offsets (x, y, z in 0..3) Morton-interleaved.
  static constexpr std::array<uint8_t, 64> kBrickBit = [] {
    std::array<uint8_t, 64> t{};
    for (unsigned i = 0; i < 64; ++i) {
      const unsigned x = i & 3, y = (i >> 2) & 3, z = (i >> 4) & 3;
      t[i] = static_cast<uint8_t>((x & 1) | (y & 1) << 1 | (z & 1) << 2 | (x >> 1) << 3 | (y >> 1) << 4 | (z >> 1) << 5);
    }
    return t;
  }();
  // Bricks along one axis that hold keys lo .. lo + n - 1.
  static size_t Bricks(size_t lo, size_t n) { return ((lo + n + 3) >> 2) - (lo >> 2); }
  uint64_t Word(size_t i) const {
    uint64_t w = 0;
    for (const auto& part : parts_) w |= part.begin()[i];
    return w;
  }
  // The aligned cube of 2^level bricks a side at brick (x, y, z), children in Morton order.
  void Emit(int level, size_t x, size_t y, size_t z, std::vector<uint64_t>* out) const {
    const size_t side = size_t{1} << level;
    if (x + side <= brick0_[0] || y + side <= brick0_[1] || z + side <= brick0_[2] || x >= brick0_[0] + bricks_[0] ||
        y >= brick0_[1] + bricks_[1] || z >= brick0_[2] + bricks_[2])
      return;
    if (level > 0) {
      const size_t h = side / 2;
      for (size_t c = 0; c < 8; ++c) Emit(level - 1, x + (c & 1) * h, y + ((c >> 1) & 1) * h, z + (c >> 2) * h, out);
      return;
    }
    uint64_t bits = Word(((z - brick0_[2]) * bricks_[1] + (y - brick0_[1])) * bricks_[0] + (x - brick0_[0]));
    if (!bits) return;
    const uint64_t base = Spread(x << 2) | (Spread(y << 2) << 1) | (Spread(z << 2) << 2);
    for (; bits; bits &= bits - 1) out->push_back(base | static_cast<uint64_t>(__builtin_ctzll(bits)));
  }
  size_t lo_[3], n_[3], brick0_[3], bricks_[3];
  std::vector<ZeroedTable> parts_;
};

// One point's ray as computeUpdate casts it: cut at max_range (< 0: unlimited), in float.
struct Ray {
  octomap::point3d end;
  bool within;  // the point itself is within range: its voxel is occupied
};
Ray RayOf(const Eigen::Vector3d& point, const octomap::point3d& origin, double maxrange) {
  const octomap::point3d p = P(point);
  const bool within = maxrange < 0.0 || (p - origin).norm() <= maxrange;
  return {within ? p : origin + (p - origin).normalized() * float(maxrange), within};
}

// Two sorted sets united (a code in both is kept once), releasing both.
std::vector<uint64_t> Unite(std::vector<uint64_t>* a, std::vector<uint64_t>* b) {
  if (b->empty()) return std::move(*a);
  if (a->empty()) return std::move(*b);
  std::vector<uint64_t> out;
  out.reserve(a->size() + b->size());
  std::set_union(a->begin(), a->end(), b->begin(), b->end(), std::back_inserter(out));
  std::vector<uint64_t>().swap(*a);
  std::vector<uint64_t>().swap(*b);
  return out;
}

}  // namespace

void ComputeUpdateSorted(const octomap::OcTree& tree, const std::vector<Eigen::Vector3d>& points,
                         const octomap::point3d& origin, double maxrange, std::vector<uint64_t>* free_out,
                         std::vector<uint64_t>* occupied_out, FreeKeySet free_kind, size_t ground) {
  const size_t n = points.size();
  const size_t ends = n - std::min(ground, n);  // points [ends, n) are ground: no endpoint
  const unsigned threads = n > 2000 ? 2 : 1;
  // Blocks of points dealt alternately to the threads: clouds are often ordered by angle or
  // range, so a contiguous half can hold most of the ray length (scan.dat's first half does).
  constexpr size_t kBlock = 256;
  auto for_each_point = [&](unsigned t, auto&& f) {
    for (size_t b = t * kBlock; b < n; b += threads * kBlock)
      for (size_t i = b; i < std::min(n, b + kBlock); ++i) f(i);
  };
  octomap::OcTreeKey key_origin;
  const bool origin_inside = tree.coordToKeyChecked(origin, key_origin);  // else no ray is cast
  // The voxels crossed (for the hash sets' size) and the box of every ray's end and the origin.
  double crossed[2] = {0, 0};
  octomap::OcTreeKey lo = key_origin, hi = key_origin;
  for (unsigned t = 0; t < threads; ++t)
    for_each_point(t, [&](size_t i) {
      const Ray ray = RayOf(points[i], origin, maxrange);
      crossed[t] += (ray.end - origin).norm() / tree.getResolution() + 1;
      octomap::OcTreeKey k;
      if (!tree.coordToKeyChecked(ray.end, k)) return;
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], k[a]);
        hi[a] = std::max(hi[a], k[a]);
      }
    });
  // One voxel of margin each side for the DDA's rounding (keys past it are kept apart anyway).
  std::array<size_t, 3> extent{};
  // (kDenseClipped, for tests: a box one voxel short of the far ends, so that keys do fall out.)
  const bool clipped = free_kind == FreeKeySet::kDenseClipped;
  for (int a = 0; a < 3; ++a) {
    if (lo[a] > 0 && !clipped) --lo[a];
    extent[a] = size_t(hi[a]) - lo[a] + (clipped ? 0 : 2);
  }
  // Dense when its bitmaps (one per thread) are no bigger than a few bytes per voxel crossing (the
  // hash sets take about 5) and small enough to scan: a room, a crater, a short-range scan. A
  // long-range outdoor scan has a box mostly of voxels no ray crosses; it takes the hash sets.
  const size_t dense_bytes = DenseKeySet::Bytes(lo, extent) * threads;
  const bool dense = origin_inside && (free_kind == FreeKeySet::kDense || clipped ||
                                       (free_kind == FreeKeySet::kAuto && dense_bytes <= (size_t(256) << 20) &&
                                        double(dense_bytes) <= std::max(4.0 * (crossed[0] + crossed[1]), 1048576.0)));
  std::unique_ptr<DenseKeySet> box;
  if (dense) box = std::make_unique<DenseKeySet>(lo, extent, threads);

  std::vector<uint64_t> free[2], occupied[2];
  auto cast = [&](unsigned t) {
    // Hash sets start at the voxels this thread's rays cross over 2.5: scan.dat crosses each
    // distinct voxel 3.9 times per thread at 10 cm (no growth) and 1.9 times at 5 cm (one).
    KeySet occupied_set(n / threads + kBlock);
    std::unique_ptr<KeySet> free_set;
    if (!dense) free_set = std::make_unique<KeySet>(static_cast<size_t>(crossed[t] / 2.5));
    std::vector<uint64_t> stray;  // dense: keys outside the box, packed
    const DenseKeySet::Inserter ins = dense ? box->MakeInserter(t) : DenseKeySet::Inserter{};
    for_each_point(t, [&](size_t i) {
      const Ray ray = RayOf(points[i], origin, maxrange);
      if (origin_inside) {
        if (dense) {
          CastRayKeys(tree, key_origin, origin, ray.end, [&stray, ins](uint64_t k) {
            if (!ins.Insert(k)) stray.push_back(k);
          });
        } else {
          CastRayKeys(tree, key_origin, origin, ray.end, [&](uint64_t k) { free_set->Insert(k); });
        }
      }
      octomap::OcTreeKey key;
      if (ray.within && i < ends && tree.coordToKeyChecked(P(points[i]), key)) occupied_set.Insert(PackKey(key));
    });
    if (free_set) {
      free[t] = free_set->TakeSorted(MortonOfPackedKey);
    } else {
      for (uint64_t& s : stray) s = MortonOfPackedKey(s);
      RadixSort48(&stray);
      stray.erase(std::unique(stray.begin(), stray.end()), stray.end());
      free[t] = std::move(stray);
    }
    occupied[t] = occupied_set.TakeSorted(MortonOfPackedKey);
  };
  if (threads == 2) {
    // An exception on the second thread (std::bad_alloc under a memory ceiling) is rethrown here,
    // on the caller's: escaping a thread's function it would end the process.
    std::exception_ptr failed;
    std::thread second([&] {
      try {
        cast(1u);
      } catch (...) {
        failed = std::current_exception();
      }
    });
    try {
      cast(0u);
    } catch (...) {
      second.join();
      throw;
    }
    second.join();
    if (failed) std::rethrow_exception(failed);
  } else {
    cast(0u);
  }
  if (dense) {
    // The strays (outside the box, so disjoint from it; none, as a rule) joined with the box.
    std::vector<uint64_t> codes = box->SortedCodes();
    box.reset();
    free[0] = Unite(&codes, &free[0]);
  }
  auto merge = [threads](std::vector<uint64_t>* parts, std::vector<uint64_t>* out) {
    if (threads == 1) *out = std::move(parts[0]);
    else *out = Unite(&parts[0], &parts[1]);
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
