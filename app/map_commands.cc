#include "map_commands.h"
#include "report.h"

#include <cairo.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <deque>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <thread>
#include <cstdio>
#include <cerrno>
#include <cstring>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cairn/bags/mcap_bag.h"
#include "cairn/common/quantile.h"
#include "cairn/geometry/polygon.h"
#include "cairn/perception/point_cloud_filters.h"
#include "cairn/perception/point_cloud_io.h"
#include "cairn/perception/world_model.h"
#include "cairn/services/dds_client.h"
#include "cairn/services/sharded_client.h"
#include "cairn/render/image_io.h"
#include "cairn/render/plot.h"
#include "cairn/services/map_messages.h"
#include "cairn/services/map_service.h"

namespace cairn::app {
namespace {

constexpr int kExitOk = 0, kExitFail = 1, kExitPartial = 3;

int Fail(const std::string& m) { return ReportFailure(m, kExitFail); }

}  // namespace

Status PclCloudFilter(const BuildMapArgs& a, std::vector<Eigen::Vector3d>* points, nlohmann::json* counts) {
  perception::PointCloudFilterOptions filter{a.voxel, a.outlier_k, a.outlier_std};
  std::vector<Eigen::Vector3d> kept;
  perception::FilterStats fs;
  CAIRN_RETURN_IF_ERROR(perception::FilterPointCloud(*points, filter, &kept, &fs));
  *counts = {{"after_voxel", fs.after_voxel}, {"after_outliers", fs.after_outliers}};
  *points = std::move(kept);
  return Status();
}

int RunMapExport(const MapExportArgs& a) {
  auto map = perception::WorldModel::Read(a.map);
  if (!map) return Fail(map.message());
  std::vector<Eigen::Vector3d> pts;
  for (const auto& [c, size] : map->OccupiedLeaves()) pts.push_back(c);
  if (a.pcd.empty() && a.ply.empty()) return Fail("give --pcd FILE and/or --ply FILE");
  if (!a.pcd.empty())
    if (auto st = perception::WritePcd(pts, a.pcd); !st.ok()) return Fail(st.message());
  if (!a.ply.empty())
    if (auto st = perception::WritePly(pts, a.ply); !st.ok()) return Fail(st.message());
  Report report;
  report["points"] = pts.size();
  report["files"] = nlohmann::json::array();
  if (!a.pcd.empty()) report["files"].push_back(a.pcd);
  if (!a.ply.empty()) report["files"].push_back(a.ply);
  report.Say("exported %zu occupied voxel centres\n", pts.size());
  return report.Done(kExitOk);
}

int RunRenderMap(const RenderMapArgs& a) {
  auto map = perception::WorldModel::Read(a.map);
  if (!map) return Fail(map.message());
  const auto s = map->Stats();
  if (s.leaves == 0) return Fail("the map is empty");
  const double r = map->resolution();
  // One picture draws at most as many cells as a slice query answers: a 524 KB map of 4 points
  // far apart spans billions of cells and used to take 4.3 GB and minutes before any pixel.
  const double cells = std::ceil((s.max.x() - s.min.x()) / r + 1) * std::ceil((s.max.y() - s.min.y()) / r + 1);
  if (!(cells <= static_cast<double>(services::kMaxSliceCells)))
    return Fail(a.map + " spans " + geometry::FullPrecision(s.max.x() - s.min.x()) + " x " +
                geometry::FullPrecision(s.max.y() - s.min.y()) + " m, " + geometry::FullPrecision(cells) +
                " cells at " + geometry::FullPrecision(r) + " m; a picture draws at most " +
                std::to_string(services::kMaxSliceCells) + " (cairn query's map_query slice answers any part of it)");
  const bool explicit_band = a.z_band.size() == 2;
  if (explicit_band && !(a.z_band[1] > a.z_band[0])) return Fail("--z-band needs LO < HI");
  // The top view's colours span the 1st to 99th percentile of the occupied voxels' heights
  // (type-7 quantiles), not their extremes: a few stray voxels at -5.9 m made every real structure
  // one colour. Voxels outside take the end colours; --z-band sets the band and drops the rest.
  double z_lo = s.min.z(), z_hi = s.max.z();
  const auto occupied = a.top ? map->OccupiedLeaves() : std::vector<std::pair<Eigen::Vector3d, double>>{};
  if (explicit_band) {
    z_lo = a.z_band[0], z_hi = a.z_band[1];
  } else if (!occupied.empty()) {
    std::vector<double> heights;
    heights.reserve(occupied.size());
    for (const auto& [c, size] : occupied) heights.push_back(c.z());
    z_lo = Quantile(heights, 0.01), z_hi = Quantile(heights, 0.99);
    if (!(z_hi > z_lo)) z_hi = z_lo + r;
  }
  perception::OccupancyGrid g;
  int columns = 0;
  if (a.top) {
    // Top view: each column coloured by its highest occupied voxel within the z band.
    g = map->Slice(s.max.z() - r / 2, s.min.x(), s.min.y(), s.max.x(), s.max.y());
    std::fill(g.data.begin(), g.data.end(), -1);
    for (const auto& [c, size] : occupied) {
      if (explicit_band && (c.z() < z_lo || c.z() > z_hi)) continue;
      const int i0 = static_cast<int>((c.x() - size / 2 - g.x0) / r), j0 = static_cast<int>((c.y() - size / 2 - g.y0) / r);
      const int n = std::max(1, static_cast<int>(size / r + 0.5));
      const int8_t v = static_cast<int8_t>(std::clamp(100.0 * (c.z() - z_lo) / std::max(1e-9, z_hi - z_lo), 1.0, 100.0));
      for (int j = j0; j < j0 + n; ++j)
        for (int i = i0; i < i0 + n; ++i)
          if (i >= 0 && j >= 0 && i < g.width && j < g.height) {
            auto& cell = g.data[static_cast<size_t>(j) * g.width + i];
            if (cell < 0) ++columns;
            cell = std::max(cell, v);
          }
    }
  } else {
    g = map->Slice(a.z, s.min.x(), s.min.y(), s.max.x(), s.max.y());
  }
  const render::PlotFrame f(g.x0, g.x0 + g.width * r, g.y0, g.y0 + g.height * r, 900, 900);
  char title[320];
  if (a.top)
    std::snprintf(title, sizeof title, "%s: top view, highest occupied voxel, colours z [%.2f, %.2f] m%s (%.2f m voxels)",
                  std::filesystem::path(a.map).filename().c_str(), z_lo, z_hi,
                  explicit_band ? "" : " (1st-99th percentile)", r);
  else
    std::snprintf(title, sizeof title, "%s: slice at z = %.3f m (%.2f m voxels)", std::filesystem::path(a.map).filename().c_str(),
                  a.z, r);
  // Top view: dark (low) to light (high) brown; slices: free white, occupied black, unknown grey.
  auto height_colour = [](double t) { return render::Rgba{0.15 + 0.75 * t, 0.1 + 0.65 * t, 0.05 + 0.45 * t, 1}; };
  const render::Rgba unknown{0.75, 0.75, 0.78, 1};
  if (Status st = render::WritePicture(a.out_stem, f.canvas_width(), f.canvas_height(), false, [&](cairo_t* cr) {
        render::BeginPlot(cr, f, unknown);
        for (int j = 0; j < g.height; ++j)
          for (int i = 0; i < g.width; ++i) {
            const int v = g.data[static_cast<size_t>(j) * g.width + i];
            if (v < 0) continue;
            const render::Rgba c = a.top ? height_colour(v / 100.0) : render::Rgba{1 - v / 100.0, 1 - v / 100.0, 1 - v / 100.0, 1};
            cairo_set_source_rgb(cr, c.r, c.g, c.b);
            cairo_rectangle(cr, f.X(g.x0 + i * r), f.Y(g.y0 + (j + 1) * r), r * f.pixels_per_unit_x() + 0.5,
                            r * f.pixels_per_unit_y() + 0.5);
            cairo_fill(cr);
          }
        render::EndPlot(cr, f, title, "x [m]", "y [m]");
        if (a.top) {
          const double y = render::DrawLegend(cr, f, {{render::LegendMark::kFill, unknown, "empty column"}}, f.top());
          render::DrawColorBar(cr, f, height_colour, z_lo, z_hi, "top voxel z [m]", y);
        } else {
          const double y = render::DrawLegend(cr, f, {{render::LegendMark::kFill, unknown, "unknown"}}, f.top());
          render::DrawColorBar(cr, f, [](double t) { return render::Rgba{1 - t, 1 - t, 1 - t, 1}; }, 0, 1,
                               "occupancy probability", y);
        }
      });
      !st.ok())
    return Fail(st.message());
  const std::string png = a.out_stem + ".png";
  Report report;
  report["file"] = png;
  report["cells"] = {g.width, g.height};
  report["resolution"] = r;
  report["view"] = a.top ? "top" : "slice";
  if (a.top) {
    report["z_band"] = {z_lo, z_hi};
    report["z_band_from"] = explicit_band ? "--z-band" : "1st-99th percentile of occupied voxel heights";
    report["occupied_columns"] = columns;
  } else {
    report["z"] = a.z;
  }
  report.Say("wrote %s (%d x %d cells of %g m, %s)\n", png.c_str(), g.width, g.height, r,
             (a.top ? "top view, " + std::to_string(columns) + " occupied columns" : "slice at z = " + std::to_string(a.z)).c_str());
  return report.Done(kExitOk);
}

int RunStereo(const StereoArgs& a) {
  auto L = render::LoadGrayPng(a.left);
  if (!L) return Fail(L.message());
  auto R = render::LoadGrayPng(a.right);
  if (!R) return Fail(R.message());
  perception::WalshStereoOptions o;
  o.window = a.window;
  o.sigma = a.sigma;
  o.max_disparity = a.max_disparity;
  o.epsilon = a.epsilon;
  o.feature_threshold = a.threshold;
  o.threads = a.threads;
  if (Status e = perception::ValidateStereo(*L, *R, o); !e.ok()) return Fail(e.message());
  const perception::PointCloudFilterOptions filter{a.voxel, a.outlier_k, a.outlier_std};
  if (!a.cloud.empty()) {
    if (!(std::isfinite(a.focal) && a.focal > 0 && std::isfinite(a.baseline) && a.baseline > 0))
      return Fail("--cloud needs --focal (pixels) and --baseline (m), both > 0");
    if (!EndsWith(a.cloud, ".pcd") && !EndsWith(a.cloud, ".ply")) return Fail("--cloud must end in .pcd or .ply");
    if (Status e = perception::ValidateFilterOptions(filter); !e.ok()) return Fail(e.message());
  }
  const auto r = perception::MatchWalshStereo(*L, *R, o);
  if (a.write_disparity)
    if (auto st = render::WritePfm(r.disparity, a.out); !st.ok()) return Fail(st.message());
  nlohmann::json j = {{"left", a.left}, {"right", a.right}, {"out", a.write_disparity ? nlohmann::json(a.out) : nlohmann::json()},
                      {"features_left", r.stats.features_left}, {"features_right", r.stats.features_right},
                      {"matches", r.stats.matches},
                      {"matched_share", double(r.stats.matches) / std::max(1, std::min(r.stats.features_left, r.stats.features_right))},
                      {"milliseconds", r.stats.milliseconds},
                      {"options", {{"window", o.window}, {"sigma", o.sigma}, {"max_disparity", o.max_disparity},
                                   {"epsilon", o.epsilon}, {"feature_threshold", o.feature_threshold}}}};
  if (!a.cloud.empty()) {
    const perception::StereoCamera cam{a.focal, a.baseline, a.cx >= 0 ? a.cx : (L->width - 1) / 2.0,
                                       a.cy >= 0 ? a.cy : (L->height - 1) / 2.0};
    std::vector<Eigen::Vector3d> pts;
    for (const auto& p : perception::DisparityToPoints(r.disparity, cam)) pts.emplace_back(p[0], p[1], p[2]);
    std::vector<Eigen::Vector3d> kept;
    perception::FilterStats fs;
    if (Status e = perception::FilterPointCloud(pts, filter, &kept, &fs); !e.ok()) return Fail(e.message());
    const Status written = EndsWith(a.cloud, ".pcd") ? perception::WritePcd(kept, a.cloud)
                                                     : perception::WritePly(kept, a.cloud);
    if (!written.ok()) return Fail(written.message());
    j["cloud"] = {{"file", a.cloud}, {"points", fs.input}, {"after_voxel", fs.after_voxel},
                  {"after_outliers", fs.after_outliers}};
  }
  if (!a.ground_truth.empty()) {
    auto G = render::LoadGrayPng(a.ground_truth);
    if (!G || G->width != r.disparity.width || G->height != r.disparity.height) return Fail("bad ground truth: " + (G ? std::string("size differs from the disparity") : G.message()));
    std::optional<perception::GrayImage> M;
    if (!a.mask.empty()) {
      auto mask = render::LoadGrayPng(a.mask);
      if (mask) M = std::move(*mask);
    }
    int evaluated = 0, w1 = 0, w2 = 0;
    for (size_t i = 0; i < r.disparity.data.size(); ++i) {
      const float d = r.disparity.data[i];
      if (d <= 0 || G->data[i] <= 0 || (M && M->data[i] <= 0)) continue;
      ++evaluated;
      const float err = std::abs(d - G->data[i]);
      w1 += err <= 1;
      w2 += err <= 2;
    }
    j["evaluated"] = evaluated;
    j["within_1px"] = evaluated ? double(w1) / evaluated : 0.0;
    j["within_2px"] = evaluated ? double(w2) / evaluated : 0.0;
  }
  std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << std::endl;
  return kExitOk;
}

int RunRecord(const RecordArgs& a, const services::DdsConfig& dds) {
  if (!(a.seconds > 0 && a.seconds <= 86400)) return Fail("--seconds must be in (0, 86400]");
  auto client = services::DdsClient::Create(dds);
  if (!client) return Fail(client.message());
  std::cerr << "recording cairn/sensors/* into " << a.out << " for " << a.seconds << " s" << std::endl;
  auto n = client->Record(a.out, std::chrono::milliseconds(static_cast<int64_t>(a.seconds * 1000)), a.max_samples);
  if (!n) return Fail(n.message());
  // Every sample that did not make it into the log is counted and said (issue "Second contact",
  // item 4: 99 of 484 recorded, no word).
  const int missed = n->lost + n->rejected;
  if (missed > 0)
    std::cerr << "cairn: " << missed << " sample(s) did not reach the recorder (" << n->lost << " lost, " << n->rejected
              << " refused by its queue of " << 100000 << ")\n";
  if (n->invalid > 0) std::cerr << "cairn: " << n->invalid << " sample(s) received but invalid, not logged\n";
  const int code = missed + n->invalid > 0 ? kExitPartial : kExitOk;
  nlohmann::json report = {{"out", a.out},    {"samples", n->written},   {"crater_sets", n->crater_sets},
                           {"invalid", n->invalid}, {"lost", n->lost}, {"rejected", n->rejected},
                           {"exit_code", code}};
  std::cout << report.dump(2) << std::endl;
  return code;
}

int RunMapSave(const MapSaveArgs& a, const services::DdsConfig& dds) {
  if (!EndsWith(a.out, ".bt"))
    return Fail("map-save writes the binary stream cairnd serves, a .bt file; got \"" + a.out + "\"");
  if (!(a.timeout > 0 && a.timeout <= 3600)) return Fail("--timeout must be in (0, 3600] s");
  auto client = services::DdsClient::Create(dds);
  if (!client) return Fail(client.message());
  auto map = client->Map(std::chrono::milliseconds(static_cast<int64_t>(a.timeout * 1000)));
  if (!map) return Fail(map.message());
  {
    std::ofstream out(a.out, std::ios::binary | std::ios::trunc);
    out.write(map->bytes.data(), static_cast<std::streamsize>(map->bytes.size()));
    out.close();
    if (!out) return Fail("cannot write " + a.out + ": " + std::strerror(errno));
  }
  nlohmann::json report = {{"out", a.out}, {"bytes", map->bytes.size()}, {"resolution", map->resolution},
                           {"seq", map->seq}};
  std::cout << report.dump(2) << std::endl;
  return kExitOk;
}

namespace {

volatile std::sig_atomic_t g_stop_play = 0;
extern "C" void StopPlay(int) { g_stop_play = 1; }

// What `cairn play` sends, in order: log records as they are, a graph's scans and a single cloud
// as point-cloud samples stamped one second apart.
Result<std::vector<services::SensorSample>> PlayableSamples(const PlayArgs& a) {
  std::vector<services::SensorSample> out;
  if (EndsWith(a.input, ".cairnlog")) {
    auto r = services::ReadSensorLog(a.input);
    if (!r) return r.error();
    if (!r->stop_reason.empty())
      std::cerr << "cairn: " << a.input << ": " << r->bad_ranges.size() << " unreadable region(s) (first: "
                << r->stop_reason << "); playing the good records\n";
    return std::move(r->samples);
  }
  auto cloud = [&](const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& origin, double t) {
    services::SensorSample s;
    s.kind = services::SampleKind::kCloud;
    s.t = t;
    s.cloud.origin = origin;
    s.cloud.max_range = a.max_range;
    s.cloud.points.reserve(pts.size());
    for (const auto& p : pts) s.cloud.points.push_back(p.cast<float>());
    out.push_back(std::move(s));
  };
  if (IsBagPath(a.input)) {  // every sample placed by the bag's TF, stamped as recorded
    auto read = bags::ReadBags({a.input}, bags::BagOptions{}, [&](const bags::PlacedScan& p) {
      out.push_back(services::SampleFromPlaced(p, a.max_range));
      return Status();
    });
    if (!read) return read.error();
    if (read->topics.empty()) return Error{a.input + " holds no sensor_msgs/PointCloud2, LaserScan or Range topic"};
    for (const auto& [topic, t] : read->topics)
      for (const auto& [why, n] : t.skipped) std::cerr << "cairn: " << topic << ": " << n << " message(s) skipped: " << why << "\n";
    return out;
  }
  if (EndsWith(a.input, ".graph")) {
    auto scans = perception::ReadScanGraph(a.input);
    if (!scans) return scans.error();
    for (size_t k = 0; k < scans->size(); ++k) cloud((*scans)[k].points_W, (*scans)[k].origin_W, double(k));
    return out;
  }
  const auto origin = ParseOrigin(a.origin);
  if (!origin) {
    return Error{"--origin must be x,y,z"};
  }
  auto pts = perception::ReadPointCloud(a.input);
  if (!pts) return pts.error();
  cloud(*pts, *origin, 0.0);
  return out;
}

// The sensor samples' topic names, for messages.
const char* SampleTopic(services::SampleKind k) {
  switch (k) {
    case services::SampleKind::kCloud: return "pointcloud";
    case services::SampleKind::kSonar: return "ultrasonic";
    case services::SampleKind::kSkin: return "skin";
    case services::SampleKind::kCraters: return "craters";
  }
  return "?";
}

// The longest wall-clock wait between two consecutive sensor samples that `cairn play` accepts
// at a --rate > 0 [s]: a longer step means the input mixes clocks (a sender's clock from 0 beside
// a wall clock at 1.8e9 s), not a pause in one recording.
constexpr double kMaxPlayStep = 3600;

// "" when the sensor samples (clouds, sonar, skin: the sender's one clock) step by at most
// kMaxPlayStep of wall time at `rate` between neighbours, either way; else which two samples do
// not, and what to do. Crater sets carry cairnd's wall clock and are never waited for.
std::string CheckPlayStamps(const std::vector<services::SensorSample>& samples, double rate) {
  if (rate == 0) return "";  // nothing is waited for
  const services::SensorSample* last = nullptr;
  int last_index = 0, index = 0;
  for (const auto& s : samples) {
    ++index;
    if (s.kind == services::SampleKind::kCraters) continue;
    if (last && !(std::abs(s.t - last->t) / rate <= kMaxPlayStep)) {
      std::ostringstream why;
      why << "sample " << index << " (" << SampleTopic(s.kind) << ", t = " << geometry::FullPrecision(s.t)
          << " s) is " << geometry::FullPrecision(s.t - last->t) << " s from sample " << last_index << " ("
          << SampleTopic(last->kind) << ", t = " << geometry::FullPrecision(last->t)
          << " s): the sensor stamps are not one clock, or the gap is more than " << kMaxPlayStep
          << " s of waiting at --rate " << rate << "; --rate 0 plays without waiting";
      return why.str();
    }
    last = &s, last_index = index;
  }
  return "";
}

}  // namespace

int RunPlay(const PlayArgs& a, const services::DdsConfig& dds) {
  if (!(a.rate >= 0 && a.rate <= 1e6)) return Fail("--rate must be in [0, 1e6] (0: as fast as acknowledged)");
  if (!(a.ack_timeout > 0 && a.ack_timeout <= 3600)) return Fail("--ack-timeout must be in (0, 3600] s");
  auto samples = PlayableSamples(a);
  if (!samples) return Fail(samples.message());
  if (samples->empty()) return Fail(a.input + " holds no samples to play");
  if (const std::string why = CheckPlayStamps(*samples, a.rate); !why.empty()) return Fail(why);
  // One client, or one per shard of a sharded world (each sample to the shards its rays touch).
  std::unique_ptr<services::DdsClient> single;
  std::unique_ptr<services::ShardedClient> sharded;
  std::vector<services::DdsClient*> clients;
  if (a.regions.empty()) {
    auto created = services::DdsClient::Create(dds);
    if (!created) return Fail(created.message());
    single = std::move(*created);
    clients = {single.get()};
  } else {
    auto table = services::RegionTable::Load(a.regions);
    if (!table) return Fail(table.message());
    auto created = services::ShardedClient::Create(std::move(*table), dds);
    if (!created) return Fail(created.message());
    sharded = std::move(*created);
    for (int i = 0; i < sharded->shards(); ++i) clients.push_back(&sharded->shard(i));
  }
  const auto shard_name = [&](size_t i) {
    return sharded ? " (shard " + sharded->table().regions()[i].name + ")" : std::string();
  };
  // Volatile topics: cairnd's readers must be there before the first sample goes out (and a
  // recorder's, with --readers 2: a sample written before a reader matched never reaches it).
  const auto wait = std::chrono::milliseconds(static_cast<int64_t>(a.ack_timeout * 1000));
  std::set<std::string> kinds;
  for (const auto& s : *samples) {
    if (s.kind == services::SampleKind::kCloud) kinds.insert("pointcloud");
    if (s.kind == services::SampleKind::kSonar) kinds.insert("ultrasonic");
    if (s.kind == services::SampleKind::kSkin) kinds.insert("skin");
  }
  for (size_t i = 0; i < clients.size(); ++i)
    for (const auto& kind : kinds)
      if (Status st = clients[i]->WaitForSensorReaders(kind, a.readers, wait); !st.ok())
        return Fail(a.readers == 1 ? "no cairnd is reading cairn/sensors/" + kind + shard_name(i) + " (waited " +
                                         std::to_string(a.ack_timeout) + " s)"
                                   : st.message() + shard_name(i) + " (--readers " + std::to_string(a.readers) + ")");
  std::signal(SIGINT, StopPlay);
  std::signal(SIGTERM, StopPlay);
  const bool kinds_with_craters = std::any_of(samples->begin(), samples->end(), [](const services::SensorSample& s) {
    return s.kind == services::SampleKind::kCraters;
  });

  const std::string prefix = "play-" + std::to_string(::getpid()) + "-";
  int sent = 0, acked = 0, rejected = 0, unanswered = 0, crater_sets = 0, rounds = 0;
  std::vector<int> sent_to(clients.size(), 0);
  std::string first_rejection;
  const auto t0 = std::chrono::steady_clock::now();
  // Crater sets of the input go out as the versions after the one each cairnd serves (a version
  // may step at most kMaxCraterVersionStep; wall-clock milliseconds, used before, jumped 1.8e12).
  uint64_t crater_version = 0;
  if (kinds_with_craters) {
    for (size_t i = 0; i < clients.size(); ++i) {
      const auto served = clients[i]->ServedCraterVersion(wait);
      if (!served) return Fail("no cairnd serves cairn/world/craters" + shard_name(i) + " (waited " +
                               std::to_string(a.ack_timeout) + " s), and the input holds crater sets");
      crater_version = std::max(crater_version, *served);
    }
  }
  // Up to kWindow samples in flight: cairnd fdatasyncs each record before acknowledging it, so
  // waiting for every acknowledgement before the next sample would play at the disk's sync rate.
  constexpr size_t kWindow = 32;
  struct Pending {
    std::string id;
    int index;
    std::vector<int> shards;
  };
  std::deque<Pending> pending;
  // A sample counts as acknowledged when every shard it went to acknowledged it.
  auto tally = [&](bool answered, bool accepted, const std::string& why) {
    if (!answered) {
      ++unanswered;
    } else if (accepted) {
      ++acked;
    } else {
      ++rejected;
      if (first_rejection.empty()) first_rejection = why;
    }
  };
  auto publish = [&](services::DdsClient* client, const std::string& id, const services::SensorSample& s) {
    if (s.kind == services::SampleKind::kCloud) return client->PublishCloud(id, s.t, s.cloud);
    if (s.kind == services::SampleKind::kSonar) return client->PublishSonar(id, s.t, s.sonar);
    if (s.kind == services::SampleKind::kSkin) return client->PublishSkin(id, s.t, s.skin);
    return Status(Error{"unknown sample kind"});
  };
  // A sample unacknowledged after --resend-after is published again with the same id (cairnd
  // acknowledges a repeat without applying it twice), until --ack-timeout: a lossy link can lose
  // what DDS's own repair does not bring back in time.
  const auto resend_after = std::chrono::milliseconds(static_cast<int64_t>(std::min(a.resend_after, a.ack_timeout) * 1000));
  int resent = 0;
  // wait_for(slice) -> optional answer; resend() -> Status. Samples and crater sets alike.
  auto wait_resending = [&](const auto& wait_for, const auto& resend) {
    const auto deadline = std::chrono::steady_clock::now() + wait;
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      auto answer = wait_for(std::max(std::chrono::milliseconds(0), std::min(left, resend_after)));
      if (answer || std::chrono::steady_clock::now() >= deadline) return answer;
      if (resend().ok()) ++resent;
    }
  };
  auto wait_ack = [&](services::DdsClient* client, const Pending& p) {
    return wait_resending([&](std::chrono::milliseconds slice) { return client->WaitAck(p.id, slice); },
                          [&] { return publish(client, p.id, (*samples)[static_cast<size_t>(p.index - 1)]); });
  };
  auto settle = [&](size_t keep) {
    while (pending.size() > keep) {
      const Pending p = pending.front();
      pending.pop_front();
      bool answered = true, accepted = true;
      std::string why;
      for (int shard : p.shards) {
        const auto ack = wait_ack(clients[static_cast<size_t>(shard)], p);
        answered = answered && ack.has_value();
        if (ack && !ack->accepted && accepted) {
          accepted = false;
          why = "sample " + std::to_string(p.index) + shard_name(static_cast<size_t>(shard)) + ": " + ack->message;
        }
      }
      tally(answered, accepted, why);
    }
  };
  // Pacing follows the sensor samples' own clock. Crater records carry cairnd's wall-clock
  // stamps (about 1.8e9 s) beside sensor times of 0-35 s: they are sent in order, never waited
  // for (at --rate 1 the first one after a sample at 35 s would have waited 57 years).
  const auto sensor_stamp = [](const services::SensorSample& s) {
    return s.kind == services::SampleKind::kCraters ? std::nullopt : std::optional<double>(s.t);
  };
  std::optional<double> stamp0;
  for (const auto& s : *samples)
    if ((stamp0 = sensor_stamp(s))) break;
  // Sleeps until `until` in slices, so SIGINT/SIGTERM stop a wait at once; a wait longer than
  // kLongWait is announced on stderr (with what to do about it).
  constexpr double kLongWait = 10;
  const auto wait_until = [&](std::chrono::steady_clock::time_point until, int index) {
    const double seconds = std::chrono::duration<double>(until - std::chrono::steady_clock::now()).count();
    if (seconds > kLongWait)
      std::cerr << "cairn: waiting " << geometry::FullPrecision(seconds) << " s for sample " << index
                << "'s stamp at --rate " << a.rate << " (--rate 0 sends without waiting; Ctrl-C stops)" << std::endl;
    while (!g_stop_play && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_until(std::min(until, std::chrono::steady_clock::now() + std::chrono::milliseconds(50)));
  };
  do {
    const auto round_start = std::chrono::steady_clock::now();
    int index = 0;
    for (const auto& s : *samples) {
      if (g_stop_play) break;
      ++index;
      const auto stamp = sensor_stamp(s);
      if (a.rate > 0 && stamp && stamp0 && std::isfinite(*stamp - *stamp0)) {
        const double at = std::max(0.0, (*stamp - *stamp0) / a.rate);
        wait_until(round_start + std::chrono::microseconds(static_cast<int64_t>(std::min(at, 1e9) * 1e6)), index);
        if (g_stop_play) break;
      }
      ++sent;
      if (s.kind == services::SampleKind::kCraters) {
        // Crater sets are answered on cairn/world/craters_ack (installed, or refused and why);
        // every shard keeps the crater layer.
        settle(0);  // in order with the samples before it
        const uint64_t version = ++crater_version;
        ++crater_sets;
        bool answered = true, accepted = true;
        std::string why;
        for (size_t i = 0; i < clients.size(); ++i) {
          if (auto st = clients[i]->PublishCraters(a.world_id, version, s.craters.craters, wait); !st.ok())
            return Fail(st.message() + shard_name(i));
          ++sent_to[i];
          // Resent (the same version: cairnd answers "installed" to a repeat) as samples are.
          const auto ack = wait_resending(
              [&](std::chrono::milliseconds slice) { return clients[i]->WaitCraterAck(a.world_id, version, slice); },
              [&] { return clients[i]->PublishCraters(a.world_id, version, s.craters.craters, wait); });
          answered = answered && ack.has_value();
          if (ack && !ack->accepted && accepted)
            accepted = false, why = "crater set " + std::to_string(index) + shard_name(i) + ": " + ack->message;
        }
        tally(answered, accepted, why);
        continue;
      }
      const std::string id = prefix + std::to_string(sent);
      const std::vector<int> shards = sharded ? sharded->Route(s) : std::vector<int>{0};
      for (int shard : shards) {
        const Status written = publish(clients[static_cast<size_t>(shard)], id, s);
        if (!written.ok()) return Fail(written.message() + shard_name(static_cast<size_t>(shard)));
        ++sent_to[static_cast<size_t>(shard)];
      }
      pending.push_back({id, index, shards});
      settle(kWindow - 1);
    }
    settle(0);
    ++rounds;
  } while ((a.loop || rounds < a.rounds) && !g_stop_play);
  nlohmann::json report = {{"input", a.input}, {"samples", samples->size()}, {"rounds", rounds},
                           {"sent", sent}, {"acknowledged", acked}, {"rejected", rejected},
                           {"unanswered", unanswered}, {"resent", resent}, {"crater_sets", crater_sets},
                           {"stopped_by_signal", g_stop_play != 0},
                           {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}};
  if (!first_rejection.empty()) report["first_rejection"] = first_rejection;
  if (sharded)
    for (size_t i = 0; i < clients.size(); ++i) report["sent_to"][sharded->table().regions()[i].name] = sent_to[i];
  std::cout << report.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << std::endl;
  return rejected + unanswered == 0 ? kExitOk : kExitPartial;
}

}  // namespace cairn::app
