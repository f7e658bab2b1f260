#include "cairn/services/map_service.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <random>

namespace cairn::services {
namespace {

namespace fs = std::filesystem;

std::string FreshDir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "/" + name + "_" + std::to_string(getpid());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A seeded stream of mixed samples: point clouds of a wall that moves, sonar cones, skin rays,
// craters (the same stream always).
std::vector<SensorSample> Stream(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<SensorSample> out;
  for (int k = 0; k < n; ++k) {
    SensorSample s;
    s.t = 0.1 * k;
    if (k % 4 == 3) {
      s.kind = SampleKind::kSonar;
      s.sonar.reading = {{0, 0, 0.3}, Eigen::Vector3d(1, 0.2 * u(rng), 0).normalized(), 2.0 + u(rng)};
    } else if (k % 7 == 5) {
      s.kind = SampleKind::kSkin;
      s.skin.hits.push_back({3, 0, 2, {0.5, 0.5, 0.5}, {0, 0, 1}, 0.2, true});
    } else if (k == 10) {
      s.kind = SampleKind::kCraters;
      s.craters.craters = {{{1, 1}, {2, 1}, {2, 2}, {1, 2}}};
    } else {
      s.kind = SampleKind::kCloud;
      s.cloud.origin = Eigen::Vector3d(0, 0, 0.5);
      const double x = 3 + 0.05 * k;
      for (int i = 0; i < 200; ++i) s.cloud.points.emplace_back(x, float(u(rng)), float(0.5 + 0.5 * u(rng)));
    }
    out.push_back(s);
  }
  return out;
}

// Appends `samples` to a log, numbered 1, 2, ... in order (as cairnd numbers what it applies).
void AppendNumbered(SensorLogWriter& w, std::vector<SensorSample> samples) {
  uint64_t seq = 0;
  for (auto& s : samples) {
    s.seq = ++seq;
    const auto st = w.Append(s, false);
    ASSERT_TRUE(st.ok()) << st.message();
  }
}

// Crater records carry the set's version (so a restart plans around the map's craters with the
// same version); a record written before the version existed ends with the rings and still reads,
// as version 0 ("not known").
TEST(SensorLog, CraterRecordsKeepTheirVersionAndOldRecordsStillRead) {
  SensorSample s;
  s.kind = SampleKind::kCraters;
  s.seq = 9;
  s.craters.craters = {{{0, 0}, {1, 0}, {1, 1}}};
  s.craters.depth = 0.7;
  s.craters.version = 12345;
  const std::string record = EncodeRecord(s);
  auto back = DecodeRecord(record);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->craters.version, 12345u);
  EXPECT_EQ(back->craters.depth, 0.7);
  // The same record as the format before: the payload without its last 8 bytes, framed again
  // (marker, length, CRC-32 of the payload).
  const std::string payload = record.substr(12, record.size() - 12 - 8);
  std::string old = record.substr(0, 4);
  const uint32_t len = static_cast<uint32_t>(payload.size());
  const uint32_t crc = static_cast<uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(payload.data()), len));
  old.append(reinterpret_cast<const char*>(&len), 4);
  old.append(reinterpret_cast<const char*>(&crc), 4);
  old += payload;
  auto legacy = DecodeRecord(old);
  ASSERT_TRUE(legacy) << "a crater record without the version trailer";
  EXPECT_EQ(legacy->craters.version, 0u);
  EXPECT_EQ(legacy->craters.craters, s.craters.craters);
}

// A cloud's ground points and sensor model (octomap_server's filter_ground_plane and
// sensor_model.*) go into its record and come back; a plain cloud's record carries neither and is
// as long as before they existed. Replaying the record gives the map the live cloud gave.
TEST(SensorLog, ACloudsGroundAndSensorModelAreLoggedWithIt) {
  SensorSample plain = Stream(1, 3)[0];
  ASSERT_EQ(plain.kind, SampleKind::kCloud);
  const size_t plain_bytes = EncodeRecord(plain).size();
  EXPECT_EQ(plain_bytes, 12 + 1 + 8 + 8 + 24 + 8 + 4 + 12 * plain.cloud.points.size());
  SensorSample s = plain;
  s.cloud.ground = 60;
  s.cloud.model = perception::SensorModel{0.8, 0.35, 0.15, 0.95};
  const std::string record = EncodeRecord(s);
  EXPECT_EQ(record.size(), plain_bytes + 4 + 32);
  auto back = DecodeRecord(record);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->cloud.ground, 60u);
  ASSERT_TRUE(back->cloud.model);
  EXPECT_EQ(*back->cloud.model, *s.cloud.model);
  EXPECT_FALSE(DecodeRecord(EncodeRecord(plain))->cloud.model);
  // The record's update is the cloud's: the last 60 points only cleared, with its model.
  perception::WorldModel live(0.1), replayed(0.1);
  std::vector<Eigen::Vector3d> pts;
  for (const auto& p : s.cloud.points) pts.push_back(p.cast<double>());
  ASSERT_TRUE(live.InsertPointCloud(pts, s.cloud.origin, -1, true, &*s.cloud.model, 60).ok());
  ApplySample(*back, &replayed);
  EXPECT_EQ(replayed.Stats().occupied_leaves, live.Stats().occupied_leaves);
  EXPECT_EQ(replayed.Stats().nodes, live.Stats().nodes);
  perception::WorldModel unfiltered(0.1);
  ApplySample(plain, &unfiltered);
  EXPECT_LT(replayed.Stats().occupied_leaves, unfiltered.Stats().occupied_leaves);
  // More ground points than points, or an unusable model, is refused before the log.
  s.cloud.ground = static_cast<uint32_t>(s.cloud.points.size() + 1);
  EXPECT_NE(ValidateSample(s).message().find("ground points"), std::string::npos);
  s.cloud.ground = 0;
  s.cloud.model->prob_hit = 0.4;
  EXPECT_NE(ValidateSample(s).message().find("prob_hit"), std::string::npos);
}

TEST(SensorLog, RoundTripAndTornTail) {
  const std::string dir = FreshDir("log");
  const std::string path = dir + "/s.cairnlog";
  {
    auto w = SensorLogWriter::Open(path);
    ASSERT_TRUE(w) << w.message();
    ASSERT_NO_FATAL_FAILURE(AppendNumbered(**w, Stream(20, 1)));
    SensorSample old;
    old.seq = 3;  // not increasing
    EXPECT_FALSE(w->Append(old, false).ok());
  }
  auto r = ReadSensorLog(path);
  ASSERT_TRUE(r) << r.message();
  EXPECT_EQ(r->samples.size(), 20u);
  EXPECT_TRUE(r->stop_reason.empty());
  EXPECT_EQ(r->samples[10].kind, SampleKind::kCraters);
  EXPECT_EQ(r->samples[0].cloud.points.size(), 200u);
  // Tear the last record in half: the reader stops at it and says where; the writer cuts it.
  const auto size = fs::file_size(path);
  fs::resize_file(path, size - 10);
  r = ReadSensorLog(path);
  ASSERT_TRUE(r) << r.message();
  EXPECT_EQ(r->samples.size(), 19u);
  EXPECT_NE(r->stop_reason.find("torn record"), std::string::npos) << r->stop_reason;
  {
    auto w = SensorLogWriter::Open(path);
    ASSERT_TRUE(w) << w.message();
    EXPECT_EQ(w->last_seq(), 19u);
  }
  EXPECT_EQ(fs::file_size(path), r->good_bytes);
  // A flipped byte is caught by the CRC.
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(r->good_bytes / 2));
    f.put('\x5a');
  }
  r = ReadSensorLog(path);
  ASSERT_TRUE(r);
  EXPECT_LT(r->samples.size(), 19u);
  EXPECT_FALSE(r->stop_reason.empty());
  EXPECT_FALSE(ReadSensorLog(dir + "/missing.cairnlog").ok());
}

// A map service's options for a test: its data dir, unsynced writes (the tests never crash the
// machine), a snapshot every `snapshot_every` samples (0: none, every sample replays).
MapService::Options TestOptions(const std::string& dir, int snapshot_every) {
  MapService::Options o;
  o.data_dir = dir;
  o.snapshot_every = snapshot_every;
  o.sync = false;
  return o;
}

// Every sample accepted, in order.
void AcceptAll(MapService& m, const std::vector<SensorSample>& samples) {
  for (const auto& s : samples) {
    const auto st = m.Accept(s);
    ASSERT_TRUE(st.ok()) << st.message();
  }
}

// Snapshot + log replay = the live map = an offline build of the log, byte for byte.
TEST(MapService, RecoveryEqualsTheLiveMapAndTheOfflineBuild) {
  const std::string dir = FreshDir("map");
  const MapService::Options o = TestOptions(dir, 7);
  std::string error, live;
  {
    auto m = MapService::Open(o);
    ASSERT_TRUE(m) << m.message();
    ASSERT_NO_FATAL_FAILURE(AcceptAll(**m, Stream(30, 2)));
    // Bad samples are refused and change nothing.
    const std::string before = m->Read([](const perception::WorldModel& w) { return w.BinaryBytes(); });
    SensorSample bad;
    bad.kind = SampleKind::kCloud;
    bad.cloud.points = {{1, 2, NAN}};
    EXPECT_FALSE(m->Accept(bad).ok());
    bad.kind = SampleKind::kSonar;
    bad.sonar.reading.range = -1;
    EXPECT_FALSE(m->Accept(bad).ok());
    bad.kind = SampleKind::kCraters;
    bad.craters.craters = {{{0, 0}, {1, 1}, {1, 0}, {0, 1}}};
    EXPECT_FALSE(m->Accept(bad).ok());
    EXPECT_EQ(m->Read([](const perception::WorldModel& w) { return w.BinaryBytes(); }), before);
    EXPECT_EQ(m->last_seq(), 30u);
    live = before;
  }
  ASSERT_TRUE(fs::exists(dir + "/snapshot.bin"));
  auto again = MapService::Open(o);
  ASSERT_TRUE(again) << again.message();
  EXPECT_EQ(again->last_seq(), 30u);
  EXPECT_EQ(again->recovered_samples(), 30 - 28);  // snapshot at 28, two replayed
  EXPECT_EQ(again->Read([](const perception::WorldModel& w) { return w.BinaryBytes(); }), live);
  perception::WorldModel offline(0.1);
  auto r = BuildMapFromLog(again->log_path(), &offline, nullptr);
  ASSERT_TRUE(r) << r.message();
  EXPECT_EQ(r->applied, 30);
  EXPECT_EQ(offline.BinaryBytes(), live);
  // New samples continue the numbering.
  EXPECT_EQ(*again->Accept(Stream(1, 3)[0]), 31u);
}


// Issue "Hostile input": one cloud of 100,000 finite points 3 km away used to exhaust memory
// (bad_alloc) after it had been logged, so every restart died on it too. It is now refused before
// the log, and the data dir keeps serving every earlier sample.
TEST(MapService, PoisonPillCloudIsRefusedBeforeTheLogAndARestartServesEverything) {
  const std::string dir = FreshDir("poison");
  const MapService::Options o = TestOptions(dir, 0);
  std::string error, live;
  {
    auto m = MapService::Open(o);
    ASSERT_TRUE(m) << m.message();
    ASSERT_NO_FATAL_FAILURE(AcceptAll(**m, Stream(12, 4)));
    live = m->Read([](const perception::WorldModel& w) { return w.BinaryBytes(); });
    SensorSample pill;
    pill.kind = SampleKind::kCloud;
    std::mt19937 rng(15);
    std::uniform_real_distribution<float> u(-1, 1);
    for (int i = 0; i < 100000; ++i) pill.cloud.points.emplace_back(3000.f, 100 * u(rng), 100 * u(rng));
    error = m->Accept(pill).message();
    EXPECT_FALSE(error.empty());
    EXPECT_NE(error.find("voxels"), std::string::npos) << error;
    SensorSample far_sonar;  // the origin (1e17, 0, 0.5) once stalled the whole server
    far_sonar.kind = SampleKind::kSonar;
    far_sonar.sonar.reading = {{1e17, 0, 0.5}, {1, 0, 0}, 2.0};
    error = m->Accept(far_sonar).message();
    EXPECT_FALSE(error.empty());
    EXPECT_NE(error.find("extent"), std::string::npos) << error;
    SensorSample huge_cone;  // a range of 1e300 with max_range 1e300 once hung start-up
    huge_cone.kind = SampleKind::kSonar;
    huge_cone.sonar.reading = {{0, 0, 0.5}, {1, 0, 0}, 1e300};
    huge_cone.sonar.model.max_range = 1e300;
    EXPECT_FALSE(m->Accept(huge_cone).ok());
    EXPECT_EQ(m->last_seq(), 12u);
    EXPECT_EQ(m->Read([](const perception::WorldModel& w) { return w.BinaryBytes(); }), live);
  }
  auto again = MapService::Open(o);
  ASSERT_TRUE(again) << again.message();
  EXPECT_EQ(again->last_seq(), 12u);
  EXPECT_EQ(again->recovered_samples(), 12);
  EXPECT_EQ(again->Read([](const perception::WorldModel& w) { return w.BinaryBytes(); }), live);
}

// A record that is valid CRC-wise but invalid under today's limits (a NaN or out-of-extent sonar
// written by an older or foreign writer) is skipped at replay: the restart comes up with the rest.
TEST(MapService, ReplaySkipsInvalidRecordsAndComesUp) {
  const std::string dir = FreshDir("replay_invalid");
  const auto stream = Stream(8, 5);
  {
    auto w = SensorLogWriter::Open(dir + "/sensors.cairnlog");
    ASSERT_TRUE(w) << w.message();
    uint64_t seq = 0;
    for (size_t k = 0; k < stream.size(); ++k) {
      SensorSample s = stream[k];
      s.seq = ++seq;
      {
    const auto st = w->Append(s, false);
    ASSERT_TRUE(st.ok()) << st.message();
  }
      if (k == 3) {
        SensorSample bad;
        bad.kind = SampleKind::kSonar;
        bad.seq = ++seq;
        bad.sonar.reading = {{NAN, 0, 0.5}, {1, 0, 0}, 2.0};
        {
    const auto st = w->Append(bad, false);
    ASSERT_TRUE(st.ok()) << st.message();
  }
        SensorSample far = bad;
        far.seq = ++seq;
        far.sonar.reading.origin_W = {1e17, 0, 0.5};
        {
    const auto st = w->Append(far, false);
    ASSERT_TRUE(st.ok()) << st.message();
  }
      }
    }
  }
  const MapService::Options o = TestOptions(dir, MapService::Options{}.snapshot_every);
  auto m = MapService::Open(o);
  ASSERT_TRUE(m) << m.message();
  EXPECT_EQ(m->recovered_samples(), 8);
  EXPECT_EQ(m->skipped_samples(), 2);
  EXPECT_EQ(m->last_seq(), 10u);
  perception::WorldModel expected(0.1);
  for (const auto& s : stream) ApplySample(s, &expected);
  EXPECT_EQ(m->Read([](const perception::WorldModel& w) { return w.BinaryBytes(); }), expected.BinaryBytes());
  perception::WorldModel offline(0.1);
  auto r = BuildMapFromLog(m->log_path(), &offline, nullptr);
  ASSERT_TRUE(r) << r.message();
  EXPECT_EQ(r->applied, 8);
  EXPECT_EQ(r->skipped, 2);
  EXPECT_EQ(offline.BinaryBytes(), expected.BinaryBytes());
}


// Issue "Hostile input": a CRC error in the first record used to make cairnd cut the log back to
// its header at start, deleting every good record behind it. Recovery now scans past it,
// quarantines the bad bytes and keeps the 19 good records.
TEST(MapService, ACorruptFirstRecordLosesNoneOfTheGoodOnesBehindIt) {
  const std::string dir = FreshDir("corrupt_first");
  const std::string path = dir + "/sensors.cairnlog";
  const auto stream = Stream(20, 6);
  {
    auto w = SensorLogWriter::Open(path);
    ASSERT_TRUE(w) << w.message();
    ASSERT_NO_FATAL_FAILURE(AppendNumbered(**w, stream));
  }
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(10 + 12 + 5);  // inside the first record's payload
    f.put('\x5a');
  }
  const MapService::Options o = TestOptions(dir, MapService::Options{}.snapshot_every);
  std::string live;
  {
    auto m = MapService::Open(o);
    ASSERT_TRUE(m) << m.message();
    EXPECT_EQ(m->recovered_samples(), 19);
    EXPECT_GT(m->quarantined_bytes(), 0u);
    EXPECT_EQ(m->last_seq(), 20u);
    perception::WorldModel expected(0.1);
    for (size_t k = 1; k < stream.size(); ++k) ApplySample(stream[k], &expected);
    live = m->Read([](const perception::WorldModel& w) { return w.BinaryBytes(); });
    EXPECT_EQ(live, expected.BinaryBytes());
    EXPECT_EQ(*m->Accept(Stream(1, 7)[0]), 21u);
  }
  EXPECT_TRUE(fs::exists(path + ".quarantine"));
  // The log was rewritten from its good records: it now reads clean, 19 + 1 records.
  auto r = ReadSensorLog(path);
  ASSERT_TRUE(r) << r.message();
  EXPECT_TRUE(r->bad_ranges.empty()) << r->stop_reason;
  EXPECT_EQ(r->samples.size(), 20u);
  EXPECT_EQ(r->samples.front().seq, 2u);
  EXPECT_EQ(r->samples.back().seq, 21u);
}

// A flipped byte in the middle costs exactly the record it hit.
TEST(SensorLog, ReaderResynchronisesAfterACorruptRecord) {
  const std::string dir = FreshDir("resync");
  const std::string path = dir + "/s.cairnlog";
  {
    auto w = SensorLogWriter::Open(path);
    ASSERT_TRUE(w) << w.message();
    ASSERT_NO_FATAL_FAILURE(AppendNumbered(**w, Stream(30, 8)));
  }
  auto clean = ReadSensorLog(path);
  ASSERT_TRUE(clean) << clean.message();
  ASSERT_EQ(clean->record_ranges.size(), 30u);
  const auto [at, n] = clean->record_ranges[12];
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(at + n / 2));
    f.put('\x00');
    f.put('\x7f');
  }
  auto r = ReadSensorLog(path);
  ASSERT_TRUE(r) << r.message();
  EXPECT_EQ(r->samples.size(), 29u);
  ASSERT_EQ(r->bad_ranges.size(), 1u);
  EXPECT_EQ(r->bad_ranges[0].first, at);
  EXPECT_EQ(r->bad_ranges[0].second, n);
  EXPECT_NE(r->stop_reason.find("CRC mismatch"), std::string::npos) << r->stop_reason;
  EXPECT_EQ(r->samples[12].seq, 14u);
}

// Issue "Hostile input", item 6: a sample that was logged but failed to apply live is marked in
// the log, and replay skips it instead of meeting the failure again (or, worse, applying it now
// so the restarted map differs from the one clients saw). The fault is injected: real input is
// validated so that it cannot fail to apply on demand.
TEST(MapService, ASampleThatFailedToApplyLiveIsMarkedAndSkippedAtReplay) {
  const std::string dir = FreshDir("marked");
  const auto stream = Stream(12, 9);
  const MapService::Options o = TestOptions(dir, 0);  // every sample comes back through replay
  std::string error, live;
  {
    MapService::Options faulty = o;
    faulty.inject_apply_fault = [&](const SensorSample& s) {
      if (s.seq == 5 || s.seq == 9) throw std::bad_alloc();
    };
    auto m = MapService::Open(faulty);
    ASSERT_TRUE(m) << m.message();
    for (size_t k = 0; k < stream.size(); ++k) {
      const auto seq = m->Accept(stream[k]);
      if (k == 4 || k == 8) {
        EXPECT_FALSE(seq) << k;
        EXPECT_NE(seq.message().find("could not be applied"), std::string::npos) << seq.message();
      } else {
        ASSERT_TRUE(seq) << seq.message();
      }
    }
    EXPECT_EQ(m->last_seq(), 12u);
    live = m->Read([](const perception::WorldModel& w) { return w.BinaryBytes(); });
  }
  auto r = ReadSensorLog(dir + "/sensors.cairnlog");
  ASSERT_TRUE(r) << r.message();
  EXPECT_TRUE(r->bad_ranges.empty()) << r->stop_reason;
  ASSERT_EQ(r->marked_failed.size(), 2u);
  EXPECT_EQ(r->marked_failed[0].first, 5u);
  EXPECT_EQ(r->marked_failed[1].first, 9u);
  EXPECT_NE(r->marked_failed[0].second.find("bad_alloc"), std::string::npos) << r->marked_failed[0].second;
  EXPECT_EQ(r->samples.size(), 10u);
  EXPECT_EQ(r->last_seq, 12u);
  // No fault now: without the marks, replay would apply samples 5 and 9.
  auto again = MapService::Open(o);
  ASSERT_TRUE(again) << again.message();
  EXPECT_EQ(again->recovered_samples(), 10);
  EXPECT_EQ(again->skipped_samples(), 2);
  EXPECT_EQ(again->Read([](const perception::WorldModel& w) { return w.BinaryBytes(); }), live);
  perception::WorldModel offline(0.1);
  auto built = BuildMapFromLog(again->log_path(), &offline, nullptr);
  ASSERT_TRUE(built) << built.message();
  EXPECT_EQ(built->applied, 10);
  EXPECT_EQ(built->skipped, 2);
  EXPECT_EQ(offline.BinaryBytes(), live);
  EXPECT_EQ(*again->Accept(stream[0]), 13u);
}

TEST(SensorLog, OnlyTheLastSampleCanBeMarkedAndAStrayMarkerIsUnreadable) {
  const std::string dir = FreshDir("marker");
  const std::string path = dir + "/s.cairnlog";
  std::string error;
  {
    auto w = SensorLogWriter::Open(path);
    ASSERT_TRUE(w) << w.message();
    EXPECT_FALSE(w->MarkFailed(1, "nothing appended yet", false).ok());
    ASSERT_NO_FATAL_FAILURE(AppendNumbered(**w, Stream(4, 10)));
    error = w->MarkFailed(3, "not the last", false).message();
    EXPECT_FALSE(error.empty());
    EXPECT_NE(error.find("seq 3, last 4"), std::string::npos) << error;
    {
    const auto st = w->MarkFailed(4, "injected", false);
    ASSERT_TRUE(st.ok()) << st.message();
  }
    EXPECT_FALSE(w->MarkFailed(4, "twice", false).ok());
  }
  auto r = ReadSensorLog(path);
  ASSERT_TRUE(r) << r.message();
  EXPECT_EQ(r->samples.size(), 3u);
  ASSERT_EQ(r->marked_failed.size(), 1u);
  EXPECT_EQ(r->marked_failed[0].second, "injected");
  // A marker copied in front of the samples names no sample: it is an unreadable region, and the
  // samples behind it are all kept.
  const auto [at, n] = r->record_ranges.back();
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string marker = bytes.substr(at, n);
  bytes.insert(10, marker);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << bytes;
  }
  r = ReadSensorLog(path);
  ASSERT_TRUE(r) << r.message();
  EXPECT_EQ(r->samples.size(), 3u);
  EXPECT_EQ(r->marked_failed.size(), 1u);
  ASSERT_EQ(r->bad_ranges.size(), 1u);
  EXPECT_EQ(r->bad_ranges[0].first, 10u);
  EXPECT_NE(r->stop_reason.find("failure marker"), std::string::npos) << r->stop_reason;
}

}  // namespace
}  // namespace cairn::services

namespace cairn::services {
namespace {

// Split reading (`cairn build-map --mpi`): the parts of a good log chain and hold exactly the
// whole log's records; a corrupt record breaks the chain.
TEST(SensorLog, PartsOfAGoodLogChainIntoTheWholeLog) {
  const std::string path = CAIRN_SOURCE_DIR "/data/world/sensors.cairnlog";
  auto whole = ReadSensorLog(path);
  ASSERT_TRUE(whole) << whole.message();
  for (int parts = 1; parts <= 7; ++parts) {
    size_t expected = 10, read = 0;
    std::vector<uint64_t> seqs;
    for (int k = 0; k < parts; ++k) {
      auto part = ReadSensorLogPart(path, k, parts);
      ASSERT_TRUE(part) << part.message();
      ASSERT_TRUE(part->clean) << part->records.stop_reason;
      read += part->bytes_read;
      if (!part->found) continue;
      EXPECT_EQ(part->first, expected) << "part " << k << " of " << parts;
      expected = part->end;
      for (const auto& s : part->records.samples) seqs.push_back(s.seq);
    }
    EXPECT_EQ(expected, whole->file_bytes);
    ASSERT_EQ(seqs.size(), whole->samples.size());
    for (size_t i = 0; i < seqs.size(); ++i) ASSERT_EQ(seqs[i], whole->samples[i].seq);
    // Each part reads its range, the header and at most the rest of its last record.
    size_t largest = 0;
    for (const auto& [at, n] : whole->record_ranges) largest = std::max(largest, n);
    EXPECT_LE(read, whole->file_bytes + parts * (10 + largest)) << parts << " parts";
  }
  // One flipped word in the middle: the part holding it is not clean.
  const std::string damaged = FreshDir("split") + "/d.cairnlog";
  fs::copy_file(path, damaged);
  {
    std::fstream f(damaged, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(whole->file_bytes / 2));
    f.write("\xff\xff\xff\xff", 4);
  }
  bool all_clean = true;
  for (int k = 0; k < 3; ++k) all_clean = all_clean && ReadSensorLogPart(damaged, k, 3)->clean;
  EXPECT_FALSE(all_clean);
  EXPECT_FALSE(ReadSensorLogPart(damaged, 3, 3));  // no such part
  EXPECT_FALSE(ReadSensorLogPart(CAIRN_SOURCE_DIR "/data/runway/craters.json", 0, 2));  // not a log
}

}  // namespace
}  // namespace cairn::services
