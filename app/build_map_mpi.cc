// cairn build-map --mpi: one OctoMap built by N MPI ranks, equal to the one-process build byte for
// byte (docs/scale.md).
//
// Why it can be identical: a voxel's log-odds depends only on the sequence of updates to that
// voxel (OctoMap's updateNode with clamping), and pruning only re-encodes equal children. So:
//  1. a Cairn log is read in disjoint byte ranges, one per rank, each rank computing what it read
//     (a damaged log is read whole by every rank); ScanGraphs are parsed by every rank and scan i
//     is computed by rank i mod N; a lone point cloud by all ranks, a share of its rays each; the
//     readings are numbered in input order on every rank;
//  2. a reading becomes OctoMap's computeUpdate key sets (perception::VoxelUpdate: sorted Morton
//     codes, so every tile — a subtree at a fixed key depth — is one contiguous run);
//  3. each tile has one owner (largest measured load first to the least loaded rank);
//     MPI_Alltoallv routes each update's runs to their owners in rounds of `batch` readings;
//  4. owners merge the parts of one reading (occupied wins across parts, as inside one cloud)
//     and apply readings in index order, so clamping and the occupied-wins rule act as in one
//     process;
//  5. rank 0 gathers every rank's leaves, hangs them in one tree (WorldModel::AddLeaves: inner
//     nodes = max of children, pruned) and writes it; or every rank writes its tiles.
#include <mpi.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <queue>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "cairn/geometry/polygon.h"
#include "cairn/perception/bounded_file.h"
#include "cairn/perception/point_cloud_io.h"
#include "cairn/services/json_keys.h"
#include "cairn/services/sensor_samples.h"
#include "cairn/services/map_service.h"
#include "cairn/services/sensor_log.h"
#include "build_map.h"
#include "tile_index.h"
#include "report.h"

namespace cairn::app {
namespace {

constexpr int kExitOk = 0, kExitFail = 1, kExitPartial = 3;
using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// One reading in the global order. Only the ranks that compute it keep its data.
struct Reading {
  enum Kind { kScan, kSample, kCraters } kind = kScan;
  bool shared = false;  // a lone point cloud: every rank computes a share of its points
  int reader = -1;      // a log record read by one rank only (split reading): that rank computes it
  size_t scan_index = 0;  // kScan of a graph: its index there (for messages)
  perception::GraphScan scan;
  double max_range = -1;
  std::optional<services::SensorSample> sample;  // kSample, kCraters
};

struct Inputs {
  std::vector<Reading> readings;
  nlohmann::json parts = nlohmann::json::array();  // what each input held (as the one-process report)
  int status = kExitOk;
};

// Rank 0 receives every rank's bytes, in rank order (others get nothing).
std::string GatherText(const std::string& mine, int ranks) {
  int n = static_cast<int>(mine.size());
  std::vector<int> counts(ranks), offsets(ranks);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  int total = 0;
  for (int r = 0; r < ranks; ++r) offsets[r] = total, total += counts[r];
  std::string all(static_cast<size_t>(total), '\0');
  MPI_Gatherv(mine.data(), n, MPI_CHAR, all.data(), counts.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
  return all;
}

bool Mine(size_t index, const Reading& r, int rank, int ranks) {
  if (r.reader >= 0) return r.reader == rank;
  return r.shared || static_cast<int>(index % static_cast<size_t>(ranks)) == rank;
}

// A Cairn log split across the ranks: each reads one byte range (ReadSensorLogPart) and computes
// the records it read; the readings are numbered in log order from the ranks' counts. Only when
// the parts chain exactly as the whole log reads (every part clean, each starting where the one
// before ended, sequence numbers rising): a damaged log is read whole by every rank, as before.
// Crater sets go to rank 0, which applies the layer at the end. False: read it whole.
bool ReadLogSplit(const std::string& path, int rank, int ranks, Inputs* in, nlohmann::json* part, double* bytes_read) {
  auto piece = services::ReadSensorLogPart(path, rank, ranks);
  // found, first, end, first_seq, last_seq, clean, samples, marked, file_bytes, ok
  constexpr int kWords = 10;
  uint64_t mine[kWords] = {0};
  if (piece) {
    mine[0] = piece->found, mine[1] = piece->first, mine[2] = piece->end, mine[3] = piece->first_seq;
    mine[4] = piece->records.last_seq, mine[5] = piece->clean, mine[6] = piece->records.samples.size();
    mine[7] = piece->records.marked_failed.size(), mine[8] = piece->file_bytes, mine[9] = 1;
  }
  std::vector<uint64_t> all(static_cast<size_t>(kWords * ranks));
  MPI_Allgather(mine, kWords, MPI_UINT64_T, all.data(), kWords, MPI_UINT64_T, MPI_COMM_WORLD);
  uint64_t expected = 10, last_seq = 0, total = 0, before = 0, marked = 0;  // 10: the header
  bool chain = true;
  for (int r = 0; r < ranks && chain; ++r) {
    const uint64_t* v = &all[static_cast<size_t>(kWords * r)];
    chain = v[9] == 1 && v[5] == 1 && v[8] == all[8];
    if (!chain || !v[0]) continue;
    chain = v[1] == expected && v[3] > last_seq;
    expected = v[2], last_seq = v[4];
    if (r < rank) before += v[6];
    total += v[6], marked += v[7];
  }
  chain = chain && expected == all[8];
  if (!chain) return false;
  *bytes_read += static_cast<double>(piece->bytes_read);
  const size_t first = in->readings.size();
  Reading elsewhere;  // a record another rank read and computes
  elsewhere.reader = ranks;
  in->readings.resize(first + total, elsewhere);
  // This rank's records; its crater sets also to rank 0 (index, record) after the loop.
  std::string craters;
  for (size_t k = 0; k < piece->records.samples.size(); ++k) {
    auto& s = piece->records.samples[k];
    const uint64_t index = first + before + k;
    Reading& r = in->readings[index];
    r.reader = rank;
    r.kind = s.kind == services::SampleKind::kCraters ? Reading::kCraters : Reading::kSample;
    if (r.kind == Reading::kCraters) {
      const std::string rec = services::EncodeRecord(s);
      const uint64_t n = rec.size();
      craters.append(reinterpret_cast<const char*>(&index), 8).append(reinterpret_cast<const char*>(&n), 8) += rec;
    }
    r.sample = std::move(s);
  }
  const std::string gathered = GatherText(craters, ranks);
  for (size_t at = 0; rank == 0 && at + 16 <= gathered.size();) {
    uint64_t index = 0, n = 0;
    std::memcpy(&index, gathered.data() + at, 8);
    std::memcpy(&n, gathered.data() + at + 8, 8);
    Reading& r = in->readings[index];
    r.kind = Reading::kCraters;
    r.sample = services::DecodeRecord(gathered.substr(at + 16, n));
    at += 16 + n;
  }
  (*part)["kind"] = "cairn_log";
  (*part)["good_bytes"] = all[8];
  (*part)["file_bytes"] = all[8];
  (*part)["unreadable_regions"] = 0;
  (*part)["unreadable_bytes"] = 0;
  (*part)["marked_failed"] = marked;
  (*part)["records"] = total;
  (*part)["read"] = "split";
  return true;
}

// Parses every input as the one-process build does and keeps the data of this rank's readings.
std::optional<std::string> ReadInputs(const BuildMapArgs& a, int rank, int ranks, Inputs* in, double* bytes_read) {
  for (const auto& path : a.inputs) {
    nlohmann::json part = {{"input", path}};
    if (EndsWith(path, ".graph")) {
      auto scans = perception::ReadScanGraph(path);
      if (!scans) return scans.message();
      part["kind"] = "scan_graph";
      part["scans"] = scans->size();
      const size_t first = in->readings.size();
      for (auto& s : *scans) {
        Reading r;
        r.max_range = a.max_range;
        r.scan_index = in->readings.size() - first;
        if (Mine(in->readings.size(), r, rank, ranks)) r.scan = std::move(s);
        std::vector<Eigen::Vector3d>().swap(s.points_W);
        in->readings.push_back(std::move(r));
      }
    } else if (EndsWith(path, ".cairnlog") && ranks > 1 && ReadLogSplit(path, rank, ranks, in, &part, bytes_read)) {
      // read in parts: every rank its own byte range
    } else if (EndsWith(path, ".cairnlog")) {
      auto log = services::ReadSensorLog(path);
      if (log) *bytes_read += static_cast<double>(log->file_bytes);
      if (!log) return log.message();
      part["kind"] = "cairn_log";
      part["read"] = "whole";
      part["good_bytes"] = log->good_bytes;
      part["file_bytes"] = log->file_bytes;
      part["unreadable_regions"] = log->bad_ranges.size();
      size_t bad = 0;
      for (const auto& [at, n] : log->bad_ranges) bad += n;
      part["unreadable_bytes"] = bad;
      part["marked_failed"] = log->marked_failed.size();
      if (!log->stop_reason.empty()) {
        part["stopped"] = log->stop_reason;
        in->status = kExitPartial;
      }
      part["records"] = log->samples.size();
      for (auto& s : log->samples) {
        Reading r;
        r.kind = s.kind == services::SampleKind::kCraters ? Reading::kCraters : Reading::kSample;
        // Crater sets are a layer rank 0 applies at the end (they never touch the tree).
        if (r.kind == Reading::kCraters ? rank == 0 : Mine(in->readings.size(), r, rank, ranks))
          r.sample = std::move(s);
        in->readings.push_back(std::move(r));
      }
    } else {
      const auto origin = ParseOrigin(a.origin);
      if (!origin) return std::string("--origin must be x,y,z");
      nlohmann::json filtered;
      auto pts = ReadCloudInput(a, path, &filtered);
      if (!pts) return pts.message();
      part["kind"] = "point_cloud";
      part["points"] = pts->size();
      if (!filtered.is_null()) part["filtered"] = filtered;
      Reading r;
      r.shared = true;
      r.max_range = a.max_range;
      r.scan.origin_W = *origin;
      // The whole cloud's refusals are the same on every rank; the share is the rank's slice.
      if (Status e = perception::WorldModel(a.resolution).ValidatePointCloud(*pts, *origin, a.max_range); !e.ok())
        return e.message();
      const size_t n = pts->size(), lo = n * rank / ranks, hi = n * (rank + 1) / ranks;
      r.scan.points_W.assign(pts->begin() + static_cast<std::ptrdiff_t>(lo), pts->begin() + static_cast<std::ptrdiff_t>(hi));
      in->readings.push_back(std::move(r));
    }
    in->parts.push_back(part);
  }
  return std::nullopt;
}

// Every rank's first error, agreed: the one of the lowest reading index wins, so every rank
// reports the message the one-process build would have reported.
std::optional<std::string> Agree(int64_t my_index, const std::string& my_error) {
  int64_t low = 0;
  MPI_Allreduce(&my_index, &low, 1, MPI_INT64_T, MPI_MIN, MPI_COMM_WORLD);
  if (low == INT64_MAX) return std::nullopt;
  // The lowest rank holding that reading's error broadcasts it.
  int mine = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &mine);
  if (my_index != low) mine = INT32_MAX;
  int root = mine;
  MPI_Allreduce(&mine, &root, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  int length = static_cast<int>(my_error.size());
  MPI_Bcast(&length, 1, MPI_INT, root, MPI_COMM_WORLD);
  std::string text = my_error;
  text.resize(static_cast<size_t>(length));
  MPI_Bcast(text.data(), length, MPI_CHAR, root, MPI_COMM_WORLD);
  return text;
}

struct Computed {
  size_t index;
  perception::VoxelUpdate update;
};

struct RankFigures {
  double readings = 0, codes = 0, codes_applied = 0, bytes_sent = 0, bytes_to_self = 0, bytes_received = 0;
  double seconds_read = 0, seconds_compute = 0, seconds_route = 0, seconds_apply = 0, seconds_gather = 0;
  double leaves = 0, peak_rss_mib = 0, tiles_owned = 0, bytes_read = 0;
  std::vector<double> Flat() const {
    return {readings, codes, codes_applied, bytes_sent, bytes_to_self, bytes_received, seconds_read, seconds_compute,
            seconds_route, seconds_apply, seconds_gather, leaves, peak_rss_mib, tiles_owned, bytes_read};
  }
  static nlohmann::json Json(const double* v) {
    return {{"readings", v[0]},      {"codes_computed", v[1]},  {"codes_applied", v[2]}, {"bytes_sent", v[3]},
            {"bytes_to_self", v[4]}, {"bytes_received", v[5]},  {"seconds_read", v[6]},  {"seconds_compute", v[7]},
            {"seconds_route", v[8]}, {"seconds_apply", v[9]},   {"seconds_gather", v[10]}, {"leaves", v[11]},
            {"peak_rss_mib", v[12]}, {"tiles_owned", v[13]}, {"log_bytes_read", v[14]}};
  }
};

double PeakRssMib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

// Tile owners: tiles by measured load (codes to apply), largest first, each to the rank with the
// least load so far (ties: lower tile code, lower rank). Every rank computes the same table.
std::unordered_map<uint64_t, int> AssignTiles(const std::vector<Computed>& mine, int tile_depth, int ranks, int rank,
                                              int* owned) {
  std::unordered_map<uint64_t, uint64_t> load;
  for (const auto& c : mine)
    for (const auto* codes : {&c.update.free, &c.update.occupied})
      for (uint64_t code : *codes) ++load[perception::SubtreeOf(code, tile_depth)];
  std::vector<uint64_t> flat;
  for (const auto& [tile, n] : load) flat.insert(flat.end(), {tile, n});
  int count = static_cast<int>(flat.size());
  std::vector<int> counts(ranks), offsets(ranks);
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  int total = 0;
  for (int r = 0; r < ranks; ++r) offsets[r] = total, total += counts[r];
  std::vector<uint64_t> all(static_cast<size_t>(total));
  MPI_Allgatherv(flat.data(), count, MPI_UINT64_T, all.data(), counts.data(), offsets.data(), MPI_UINT64_T,
                 MPI_COMM_WORLD);
  std::map<uint64_t, uint64_t> merged;
  for (size_t i = 0; i + 1 < all.size(); i += 2) merged[all[i]] += all[i + 1];
  std::vector<std::pair<uint64_t, uint64_t>> order(merged.begin(), merged.end());
  std::stable_sort(order.begin(), order.end(), [](const auto& x, const auto& y) { return x.second > y.second; });
  using Slot = std::pair<uint64_t, int>;  // (load so far, rank)
  std::priority_queue<Slot, std::vector<Slot>, std::greater<Slot>> slots;
  for (int r = 0; r < ranks; ++r) slots.push({0, r});
  std::unordered_map<uint64_t, int> owner;
  *owned = 0;
  for (const auto& [tile, n] : order) {
    auto [sum, r] = slots.top();
    slots.pop();
    owner[tile] = r;
    if (r == rank) ++*owned;
    slots.push({sum + n, r});
  }
  return owner;
}

// Wire form of one update part: index, model (4 doubles), free count, occupied count, codes.
constexpr size_t kHeaderWords = 7;
void PutModel(const perception::SensorModel& m, uint64_t* w) {
  const double v[4] = {m.prob_hit, m.prob_miss, m.clamp_min, m.clamp_max};
  std::memcpy(w, v, sizeof v);
}
perception::SensorModel TakeModel(const uint64_t* w) {
  double v[4];
  std::memcpy(v, w, sizeof v);
  return {v[0], v[1], v[2], v[3]};
}

// Appends the runs of `u` that each rank owns to that rank's send buffer.
void Split(size_t index, const perception::VoxelUpdate& u, const std::unordered_map<uint64_t, int>& owner,
           int tile_depth, std::vector<std::vector<uint64_t>>* free_of, std::vector<std::vector<uint64_t>>* occ_of,
           std::vector<std::vector<uint64_t>>* send) {
  const int ranks = static_cast<int>(send->size());
  for (int r = 0; r < ranks; ++r) (*free_of)[r].clear(), (*occ_of)[r].clear();
  auto deal = [&](const std::vector<uint64_t>& codes, std::vector<std::vector<uint64_t>>* to) {
    uint64_t tile = ~0ULL;
    int r = 0;
    for (uint64_t c : codes) {
      const uint64_t t = perception::SubtreeOf(c, tile_depth);
      if (t != tile) tile = t, r = owner.at(t);
      (*to)[r].push_back(c);
    }
  };
  deal(u.free, free_of);
  deal(u.occupied, occ_of);
  for (int r = 0; r < ranks; ++r) {
    if ((*free_of)[r].empty() && (*occ_of)[r].empty()) continue;
    auto& out = (*send)[r];
    const size_t at = out.size();
    out.resize(at + kHeaderWords);
    out[at] = index;
    PutModel(u.model, &out[at + 1]);
    out[at + 5] = (*free_of)[r].size();
    out[at + 6] = (*occ_of)[r].size();
    out.insert(out.end(), (*free_of)[r].begin(), (*free_of)[r].end());
    out.insert(out.end(), (*occ_of)[r].begin(), (*occ_of)[r].end());
  }
}

// The parts of one reading from several ranks as one update: occupied wins across parts.
perception::VoxelUpdate MergeParts(std::vector<perception::VoxelUpdate>& parts) {
  if (parts.size() == 1) return std::move(parts[0]);
  perception::VoxelUpdate u;
  u.model = parts[0].model;
  std::vector<uint64_t> free;
  for (auto& p : parts) {
    std::vector<uint64_t> f, o;
    std::set_union(free.begin(), free.end(), p.free.begin(), p.free.end(), std::back_inserter(f));
    std::set_union(u.occupied.begin(), u.occupied.end(), p.occupied.begin(), p.occupied.end(), std::back_inserter(o));
    free.swap(f);
    u.occupied.swap(o);
  }
  std::set_difference(free.begin(), free.end(), u.occupied.begin(), u.occupied.end(), std::back_inserter(u.free));
  return u;
}

std::vector<uint64_t> Exchange(std::vector<std::vector<uint64_t>>& send, RankFigures* f, int rank) {
  const int ranks = static_cast<int>(send.size());
  std::vector<int> scount(ranks), rcount(ranks), soff(ranks), roff(ranks);
  std::vector<uint64_t> flat;
  for (int r = 0; r < ranks; ++r) {
    soff[r] = static_cast<int>(flat.size());
    scount[r] = static_cast<int>(send[r].size());
    (r == rank ? f->bytes_to_self : f->bytes_sent) += 8.0 * send[r].size();
    flat.insert(flat.end(), send[r].begin(), send[r].end());
    std::vector<uint64_t>().swap(send[r]);
  }
  MPI_Alltoall(scount.data(), 1, MPI_INT, rcount.data(), 1, MPI_INT, MPI_COMM_WORLD);
  int total = 0;
  for (int r = 0; r < ranks; ++r) {
    roff[r] = total;
    total += rcount[r];
    if (r != rank) f->bytes_received += 8.0 * rcount[r];
  }
  std::vector<uint64_t> got(static_cast<size_t>(total));
  MPI_Alltoallv(flat.data(), scount.data(), soff.data(), MPI_UINT64_T, got.data(), rcount.data(), roff.data(),
                MPI_UINT64_T, MPI_COMM_WORLD);
  return got;
}

std::vector<uint64_t> PackLeaves(const std::vector<perception::OctreeLeaf>& leaves) {
  std::vector<uint64_t> out;
  out.reserve(2 * leaves.size());
  for (const auto& l : leaves) {
    uint32_t bits;
    std::memcpy(&bits, &l.log_odds, 4);
    out.push_back(l.code);
    out.push_back(static_cast<uint64_t>(l.depth) << 32 | bits);
  }
  return out;
}
std::vector<perception::OctreeLeaf> UnpackLeaves(const uint64_t* w, size_t n) {
  std::vector<perception::OctreeLeaf> out(n / 2);
  for (size_t i = 0; i < out.size(); ++i) {
    const uint32_t bits = static_cast<uint32_t>(w[2 * i + 1]);
    out[i].code = w[2 * i];
    out[i].depth = static_cast<int>(w[2 * i + 1] >> 32);
    std::memcpy(&out[i].log_odds, &bits, 4);
  }
  return out;
}

// Leaves per tile; a leaf bigger than a tile (all its tiles owned here and uniform) is cut into
// tile-sized leaves so that every tile file holds only its own subtree.
std::map<uint64_t, std::vector<perception::OctreeLeaf>> LeavesByTile(const std::vector<perception::OctreeLeaf>& leaves,
                                                                     int tile_depth) {
  std::map<uint64_t, std::vector<perception::OctreeLeaf>> by;
  for (const auto& l : leaves) {
    if (l.depth >= tile_depth) {
      by[perception::SubtreeOf(l.code, tile_depth)].push_back(l);
      continue;
    }
    const int extra = 3 * (tile_depth - l.depth);
    const uint64_t first = perception::SubtreeOf(l.code, l.depth) << extra;
    for (uint64_t t = first; t < first + (1ULL << extra); ++t)
      by[t].push_back({t << (3 * (16 - tile_depth)), tile_depth, l.log_odds});
  }
  return by;
}

std::string Hex(uint64_t v) {
  char b[24];
  std::snprintf(b, sizeof b, "%012llx", static_cast<unsigned long long>(v));
  return b;
}

nlohmann::json CraterJson(const perception::WorldModel& m) {
  nlohmann::json rings = nlohmann::json::array();
  for (const auto& ring : m.craters()) {
    nlohmann::json r = nlohmann::json::array();
    for (const auto& v : ring) r.push_back({v.x, v.y});
    rings.push_back(r);
  }
  return rings;
}

// Writes this rank's tiles; returns their index entries (rank 0 collects them).
std::optional<std::string> WriteTiles(const perception::WorldModel& local, const BuildMapArgs& a, int rank,
                                      nlohmann::json* entries) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(fs::path(a.tiles) / "tiles", ec);
  if (ec) return "cannot create " + a.tiles + "/tiles: " + ec.message();
  for (auto& [tile, leaves] : LeavesByTile(local.Leaves(), a.tile_depth)) {
    perception::WorldModel t(a.resolution);
    if (Status e = t.AddLeaves(leaves); !e.ok()) return e.message();
    const std::string file = "tiles/" + Hex(tile) + ".ot";
    if (auto st = t.WriteFull((fs::path(a.tiles) / file).string()); !st.ok()) return st.message();
    const auto [lo, hi] = perception::TileBox(tile, a.tile_depth, a.resolution);
    const auto s = t.Stats();
    entries->push_back({{"tile", Hex(tile)}, {"file", file}, {"owner", rank}, {"min", {lo.x(), lo.y(), lo.z()}},
                        {"max", {hi.x(), hi.y(), hi.z()}}, {"nodes", s.nodes}, {"leaves", s.leaves},
                        {"occupied_leaves", s.occupied_leaves}});
  }
  return std::nullopt;
}


int Build(const BuildMapArgs& a, int rank, int ranks) {
  auto fail = [&](const std::string& m) { return rank == 0 ? ReportFailure(m, kExitFail) : kExitFail; };
  RankFigures fig;
  const auto t_start = Clock::now();
  auto t = Clock::now();
  Inputs in;
  std::string read_error;
  if (auto e = ReadInputs(a, rank, ranks, &in, &fig.bytes_read)) read_error = *e;
  if (auto e = Agree(read_error.empty() ? INT64_MAX : 0, read_error)) return fail(*e);
  fig.seconds_read = Since(t);

  // Compute this rank's updates (and the log records the one-process build would skip).
  t = Clock::now();
  perception::WorldModel local(a.resolution, a.sensor_model);
  std::vector<Computed> mine;
  int64_t first_error = INT64_MAX;
  std::string error;
  int skipped = 0;
  for (size_t i = 0; i < in.readings.size() && first_error == INT64_MAX; ++i) {
    Reading& r = in.readings[i];
    if (r.kind == Reading::kCraters || !Mine(i, r, rank, ranks)) continue;
    ++fig.readings;
    if (r.kind == Reading::kScan) {
      Computed c{i, {}};
      if (Status e = local.ComputePointCloudUpdate(r.scan.points_W, r.scan.origin_W, r.max_range, &c.update); !e.ok()) {
        first_error = static_cast<int64_t>(i);
        error = (r.shared ? "" : "scan " + std::to_string(r.scan_index) + ": ") + e.message();
      }
      std::vector<Eigen::Vector3d>().swap(r.scan.points_W);
      if (first_error == INT64_MAX) mine.push_back(std::move(c));
      continue;
    }
    // A log sample: skipped as BuildMapFromLog skips it (invalid today, or failing to apply).
    if (!services::ValidateSample(*r.sample, a.resolution).ok()) {
      ++skipped;
    } else {
      try {
        if (auto u = services::SampleUpdate(*r.sample, local)) mine.push_back({i, std::move(*u)});
      } catch (const std::exception&) {
        ++skipped;
      }
    }
    r.sample.reset();
  }
  if (auto e = Agree(first_error, error)) return fail(*e);
  for (const auto& c : mine) fig.codes += static_cast<double>(c.update.free.size() + c.update.occupied.size());
  fig.seconds_compute = Since(t);

  // Owners, then rounds of `batch` readings: route, merge the parts of each reading, apply in order.
  t = Clock::now();
  int owned = 0;
  const auto owner = AssignTiles(mine, a.tile_depth, ranks, rank, &owned);
  fig.tiles_owned = owned;
  double apply_seconds = 0;
  std::vector<std::vector<uint64_t>> send(ranks), free_of(ranks), occ_of(ranks);
  size_t next = 0;
  const size_t total = in.readings.size();
  for (size_t lo = 0; lo < total || lo == 0; lo += static_cast<size_t>(a.batch)) {
    const size_t hi = std::min(total, lo + static_cast<size_t>(a.batch));
    for (; next < mine.size() && mine[next].index < hi; ++next) {
      Split(mine[next].index, mine[next].update, owner, a.tile_depth, &free_of, &occ_of, &send);
      std::vector<uint64_t>().swap(mine[next].update.free);
      std::vector<uint64_t>().swap(mine[next].update.occupied);
    }
    const std::vector<uint64_t> got = Exchange(send, &fig, rank);
    std::map<uint64_t, std::vector<perception::VoxelUpdate>> parts;  // by reading index
    for (size_t w = 0; w + kHeaderWords <= got.size();) {
      perception::VoxelUpdate u;
      u.model = TakeModel(&got[w + 1]);
      const size_t nf = got[w + 5], no = got[w + 6], at = w + kHeaderWords;
      u.free.assign(got.begin() + static_cast<std::ptrdiff_t>(at), got.begin() + static_cast<std::ptrdiff_t>(at + nf));
      u.occupied.assign(got.begin() + static_cast<std::ptrdiff_t>(at + nf),
                        got.begin() + static_cast<std::ptrdiff_t>(at + nf + no));
      parts[got[w]].push_back(std::move(u));
      w = at + nf + no;
    }
    const auto t_apply = Clock::now();
    for (auto& [index, p] : parts) {
      const perception::VoxelUpdate u = MergeParts(p);
      fig.codes_applied += static_cast<double>(u.free.size() + u.occupied.size());
      local.ApplyUpdate(u);
    }
    apply_seconds += Since(t_apply);
    if (hi >= total) break;
  }
  fig.seconds_apply = apply_seconds;
  fig.seconds_route = Since(t) - apply_seconds;

  // Crater sets (rank 0 kept them): the layer the one-process build ends with.
  t = Clock::now();
  const std::vector<perception::OctreeLeaf> leaves = local.Leaves();
  fig.leaves = static_cast<double>(leaves.size());
  int status = in.status;
  perception::WorldModel craters(a.resolution);
  if (rank == 0)
    for (const auto& r : in.readings)
      if (r.kind == Reading::kCraters && r.sample) {
        if (!services::ValidateSample(*r.sample, a.resolution).ok()) ++skipped;
        else static_cast<void>(craters.SetCraters(r.sample->craters.craters, r.sample->craters.depth));  // validated
      }
  int skipped_all = 0;
  MPI_Reduce(&skipped, &skipped_all, 1, MPI_INT, MPI_SUM, 0, MPI_COMM_WORLD);

  nlohmann::json tile_entries = nlohmann::json::array();
  std::string tile_error;
  if (!a.tiles.empty())
    if (auto e = WriteTiles(local, a, rank, &tile_entries)) tile_error = *e;
  if (auto e = Agree(tile_error.empty() ? INT64_MAX : rank, tile_error)) return fail(*e);

  std::optional<perception::WorldModel> gathered;
  std::string merge_error;  // rank 0 only: reported after the last collective call
  const bool gather = a.tiles.empty() || a.out_given;
  if (gather) {
    const std::vector<uint64_t> packed = PackLeaves(leaves);
    int n = static_cast<int>(packed.size());
    std::vector<int> counts(ranks), offsets(ranks);
    MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    int sum = 0;
    for (int r = 0; r < ranks; ++r) offsets[r] = sum, sum += counts[r];
    std::vector<uint64_t> all(rank == 0 ? static_cast<size_t>(sum) : 0);
    MPI_Gatherv(packed.data(), n, MPI_UINT64_T, all.data(), counts.data(), offsets.data(), MPI_UINT64_T, 0,
                MPI_COMM_WORLD);
    if (rank == 0) {
      gathered.emplace(a.resolution);
      if (Status e = gathered->AddLeaves(UnpackLeaves(all.data(), all.size())); !e.ok()) merge_error = "merging ranks: " + e.message();
      if (!craters.craters().empty())  // craters.craters() were accepted by SetCraters before
        static_cast<void>(gathered->SetCraters(craters.craters(), craters.crater_depth()));
    }
  }
  fig.seconds_gather = Since(t);
  fig.peak_rss_mib = PeakRssMib();
  const std::string entries_text = GatherText(tile_entries.dump(), ranks);
  const std::vector<double> flat = fig.Flat();
  std::vector<double> figures(rank == 0 ? flat.size() * ranks : 0);
  MPI_Gather(flat.data(), static_cast<int>(flat.size()), MPI_DOUBLE, figures.data(), static_cast<int>(flat.size()),
             MPI_DOUBLE, 0, MPI_COMM_WORLD);
  if (rank != 0) return kExitOk;
  if (!merge_error.empty()) return fail(merge_error);

  nlohmann::json report;
  if (a.inputs.size() == 1) {
    report = in.parts[0];
  } else {
    report["input"] = a.inputs;
    report["parts"] = in.parts;
  }
  if (in.parts.size() == 1 && report["kind"] == "cairn_log") {
    report["skipped"] = skipped_all + report["marked_failed"].get<int>();
    report["samples"] = report["records"].get<int>() - skipped_all;
  }
  report["insertion"] = "cairn";
  nlohmann::json per_rank = nlohmann::json::array();
  double sent = 0, points = 0;
  for (int r = 0; r < ranks; ++r) {
    per_rank.push_back(RankFigures::Json(&figures[flat.size() * r]));
    sent += figures[flat.size() * r + 3];
  }
  for (const auto& p : in.parts) {
    if (p.contains("points")) points += p["points"].get<double>();
  }
  report["mpi"] = {{"ranks", ranks}, {"tile_depth", a.tile_depth},
                   {"tile_edge_m", std::ldexp(a.resolution, 16 - a.tile_depth)}, {"batch", a.batch},
                   {"readings", in.readings.size()}, {"bytes_routed", sent}, {"per_rank", per_rank}};
  if (points > 0) report["mpi"]["bytes_routed_per_point"] = sent / points;
  if (!a.tiles.empty()) {
    nlohmann::json index = {{"format", "cairn-tiles-1"}, {"resolution", a.resolution}, {"tile_depth", a.tile_depth},
                            {"tile_edge_m", std::ldexp(a.resolution, 16 - a.tile_depth)}, {"ranks", ranks},
                            {"craters", CraterJson(craters)}, {"crater_depth", craters.crater_depth()},
                            {"tiles", nlohmann::json::array()}};
    // Each rank's entries arrive as one JSON array text after another.
    size_t at = 0;
    while (at < entries_text.size()) {
      size_t depth = 0, end = at;
      for (; end < entries_text.size(); ++end) {
        if (entries_text[end] == '[') ++depth;
        if (entries_text[end] == ']' && --depth == 0) break;
      }
      for (auto& e : nlohmann::json::parse(entries_text.substr(at, end + 1 - at))) index["tiles"].push_back(e);
      at = end + 1;
    }
    std::sort(index["tiles"].begin(), index["tiles"].end(),
              [](const nlohmann::json& x, const nlohmann::json& y) { return x["tile"] < y["tile"]; });
    const std::string path = (std::filesystem::path(a.tiles) / "index.json").string();
    std::ofstream f(path);
    f << index.dump(1) << "\n";
    if (!f) return fail("cannot write " + path);
    report["tiles"] = {{"dir", a.tiles}, {"index", path}, {"count", index["tiles"].size()}};
  }
  if (gathered) {
    const Status written = EndsWith(a.out, ".bt") ? gathered->WriteBinary(a.out) : gathered->WriteFull(a.out);
    if (!written.ok()) return fail(written.message());
    report["out"] = a.out;
    report["stats"] = StatsJson(gathered->Stats());
  }
  report["seconds"] = Since(t_start);
  std::cout << report.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << std::endl;
  return status;
}

}  // namespace

int RunBuildMapMpi(const BuildMapArgs& a) {
  if (a.plain) return ReportFailure("--mpi uses Cairn's insertion; --plain (OctoMap's insertPointCloud) is one process only", kExitFail);
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) MPI_Init(nullptr, nullptr);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  int status = kExitFail;
  try {
    status = Build(a, rank, ranks);
  } catch (const std::exception& e) {
    std::cerr << "cairn: rank " << rank << ": " << e.what() << "\n";
    MPI_Abort(MPI_COMM_WORLD, kExitFail);
  }
  MPI_Finalize();
  return status;
}

constexpr size_t kMaxTileIndexBytes = 64u << 20;

int RunMapMerge(const MapMergeArgs& a) {
  if (!EndsWith(a.out, ".bt") && !EndsWith(a.out, ".ot")) return ReportFailure("--out must end in .bt or .ot", kExitFail);
  // The bounded reader: a FIFO, a device or a directory in place of the index is refused (a
  // plain ifstream blocked for ever on a FIFO).
  auto text = perception::ReadRegularFile(a.index, kMaxTileIndexBytes);
  if (!text) return ReportFailure(a.index + ": " + text.message(), kExitFail);
  auto index = ParseTileIndex(*text);
  if (!index) return ReportFailure(a.index + ": " + index.message(), kExitFail);
  {
    const double res = index->resolution;
    perception::WorldModel merged(res);
    const auto dir = std::filesystem::path(a.index).parent_path();
    for (const auto& name : index->files) {
      const std::string file = (dir / name).string();
      auto tile = perception::WorldModel::Read(file);
      if (!tile) return ReportFailure(tile.message(), kExitFail);
      if (tile->resolution() != res) return ReportFailure(file + ": resolution differs from the index", kExitFail);
      if (Status err = merged.AddLeaves(tile->Leaves()); !err.ok()) return ReportFailure(file + ": " + err.message(), kExitFail);
    }
    if (!index->craters.empty())
      if (Status e = merged.SetCraters(index->craters, index->crater_depth); !e.ok()) return ReportFailure(e.message(), kExitFail);
    const Status written = EndsWith(a.out, ".bt") ? merged.WriteBinary(a.out) : merged.WriteFull(a.out);
    if (!written.ok()) return ReportFailure(written.message(), kExitFail);
    Report report;
    report["tiles"] = index->files.size();
    report["out"] = a.out;
    report["stats"] = StatsJson(merged.Stats());
    report.Say("merged %zu tiles into %s\n", index->files.size(), a.out.c_str());
    return report.Done(kExitOk);
  }
}

}  // namespace cairn::app
