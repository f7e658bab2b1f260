// ROS 2 bags written by other people's writers from the same messages as ROS's writer put in
// scans.bag: MCAP by Foxglove's @mcap/core with @foxglove/rosmsg2-serialization (installed by this
// test into its own folder at pinned versions; write_ros2_mcap.mjs), chunked with no compression,
// zstd or lz4, and unchunked; SQLite (.db3, rosbag2's schema) by Python's sqlite3 with the same
// CDR bytes (write_ros2_db3.py), whole and as a split bag directory (metadata.yaml). Every one gives the ROS 1 bag's map byte for byte. Damaged files
// are clear errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bags/bag_test_support.h"
#include "cairn/bags/mcap_bag.h"
#include "mcap_reader.h"
#include "ros2_messages.h"

namespace cairn::bags {
namespace {

namespace fs = std::filesystem;
using testing::CliRun;
using testing::Slurp;

// The npm packages, pinned (the writer's versions are part of the test).
constexpr const char* kPackages =
    "@mcap/core@2.2.2 @foxglove/rosmsg@5.0.5 @foxglove/rosmsg2-serialization@3.1.0 @foxglove/wasm-zstd@1.0.1 "
    "lz4js@0.2.0";
const char* kVariants[] = {"scans_none.mcap", "scans_zstd.mcap", "scans_lz4.mcap", "scans_none_flat.mcap", "scans.db3",
                           "split"};  // a bag directory: metadata.yaml naming two .db3 files

class McapBag : public testing::WrittenBags<McapBag> {
 public:
  static constexpr const char* kFolder = "mcap_bags";
  // python3-rosbag's ROS 1 bags, then Foxglove's MCAP writer (npm, pinned) and rosbag2's SQLite
  // layout for the same scenarios.
  static std::string WriteCommand(const std::string& dir) {
    const std::string npm = dir + "/npm", src = std::string(CAIRN_SOURCE_DIR) + "/tests/bags/";
    fs::create_directories(npm);
    std::ofstream(npm + "/package.json") << R"({"private": true, "type": "module"})";
    fs::copy_file(src + "write_ros2_mcap.mjs", npm + "/write_ros2_mcap.mjs");
    std::string cmd = "/usr/bin/python3 " + src + "write_ros1_bags.py " + dir + " && cd " + npm +
                      " && npm install --no-audit --no-fund --no-save " + kPackages;
    for (const char* c : {"none yes", "zstd yes", "lz4 yes", "none no", "cdr", "zstd yes ranges", "cdr ranges",
                          "zstd yes scans even", "zstd yes scans odd"})
      cmd += " && node write_ros2_mcap.mjs " + dir + " " + c;
    cmd += " && /usr/bin/python3 " + src + "write_ros2_db3.py " + dir;
    cmd += " && /usr/bin/python3 " + src + "write_ros2_db3.py " + dir + " ranges";
    return cmd;
  }
};

TEST_F(McapBag, EveryVariantGivesTheRos1BagsMapByteForByte) {
  const CliRun ros1 = Cairn("build-map " + Path("scans.bag") + " --out " + Path("ros1.bt") + " --quiet");
  ASSERT_EQ(ros1.code, 0) << ros1.err;
  const std::string expected = Slurp(Path("ros1.bt"));
  ASSERT_GT(expected.size(), 1000u);
  for (const char* variant : kVariants) {
    const CliRun run = Cairn("build-map " + Path(variant) + " --out " + Path("mcap.bt") + " --quiet");
    ASSERT_EQ(run.code, 0) << variant << ": " << run.err;
    const auto report = nlohmann::json::parse(run.out);
    const std::string v = variant;
    EXPECT_EQ(report["kind"], v == "split" ? "ros2_bag_directory" : v.find(".db3") != std::string::npos ? "ros2_sqlite" : "ros2_mcap");
    EXPECT_EQ(report["topics"]["/points"]["type"], "sensor_msgs/msg/PointCloud2");
    EXPECT_EQ(report["topics"]["/points"]["used"], 21) << variant;
    EXPECT_EQ(report["tf_transforms"], 81);
    EXPECT_EQ(report["tf_static_transforms"], 1);
    EXPECT_TRUE(Slurp(Path("mcap.bt")) == expected) << variant << ": the map differs from the ROS 1 bag's";
  }
}

// sensor_msgs/msg/Range in MCAP and SQLite (ranges.bag's messages, Foxglove's CDR serializer):
// the ROS 1 bag's map byte for byte, with the same readings used and skipped.
TEST_F(McapBag, RangeReadingsGiveTheRos1BagsMap) {
  const CliRun ros1 = Cairn("build-map " + Path("ranges.bag") + " --out " + Path("ranges1.bt") + " --quiet");
  ASSERT_EQ(ros1.code, 0) << ros1.err;
  const std::string expected = Slurp(Path("ranges1.bt"));
  for (const char* variant : {"ranges_zstd.mcap", "ranges.db3"}) {
    const CliRun run = Cairn("build-map " + Path(variant) + " --out " + Path("ranges2.bt") + " --quiet");
    ASSERT_EQ(run.code, 0) << variant << ": " << run.err;
    const auto sonar = nlohmann::json::parse(run.out)["topics"]["/sonar"];
    EXPECT_EQ(sonar["type"], "sensor_msgs/msg/Range") << variant;
    EXPECT_EQ(sonar["used"], 2) << variant;
    EXPECT_EQ(sonar["no_return_beams"], 1) << variant;
    EXPECT_EQ(sonar["skipped"].size(), 4u) << variant << ": " << run.out;
    EXPECT_TRUE(Slurp(Path("ranges2.bt")) == expected) << variant << ": the map differs from the ROS 1 bag's";
  }
}

// Two recordings whose messages interleave in time (the odd-numbered clouds in one file; the
// even-numbered ones and every transform in the other), given in either order: merged by log
// time, as ROS 1 bags are, the clouds arrive in stamp order and the map is the ROS 1 bag's.
TEST_F(McapBag, SeveralFilesAreMergedByLogTime) {
  const CliRun ros1 = Cairn("build-map " + Path("scans.bag") + " --out " + Path("merged1.bt") + " --quiet");
  ASSERT_EQ(ros1.code, 0) << ros1.err;
  const std::vector<std::string> odd_even = {Path("scans_zstd_odd.mcap"), Path("scans_zstd_even.mcap")};
  for (const auto& files : {odd_even, std::vector<std::string>(odd_even.rbegin(), odd_even.rend())}) {
    std::vector<double> stamps;
    auto read = ReadMcapBags(files, {}, [&](const PlacedScan& s) {
      stamps.push_back(s.stamp);
      return Status();
    });
    ASSERT_TRUE(read) << read.message();
    EXPECT_EQ(stamps.size(), 21u);
    EXPECT_TRUE(std::is_sorted(stamps.begin(), stamps.end())) << "the files were read one after another";
    const CliRun run = Cairn("build-map " + files[0] + " " + files[1] + " --out " + Path("merged2.bt") + " --quiet");
    ASSERT_EQ(run.code, 0) << run.err;
    EXPECT_TRUE(Slurp(Path("merged2.bt")) == Slurp(Path("merged1.bt"))) << "the map differs from the ROS 1 bag's";
  }
  // A damaged file among them is an error naming it, whichever file it is.
  std::string cut = Slurp(Path("scans_zstd_even.mcap"));
  std::ofstream(Path("cut_even.mcap"), std::ios::binary) << cut.substr(0, cut.size() / 2);
  const CliRun damaged = Cairn("build-map " + Path("scans_zstd_odd.mcap") + " " + Path("cut_even.mcap") + " --out " +
                               Path("merged3.bt") + " --quiet");
  EXPECT_EQ(damaged.code, 1) << damaged.err;
  EXPECT_NE(damaged.err.find("cut_even.mcap"), std::string::npos) << damaged.err;
}

// `cairn bag-info` of ROS 2 bags, as `ros2 bag info` shows them: the same topics, counts and TF
// tree as rosbag's index of the ROS 1 bag holding the same messages, whether an MCAP file's
// summary section answered or the file was scanned.
TEST_F(McapBag, BagInfoOfRos2BagsMatchesTheRos1Bag) {
  const CliRun ros1 = Cairn("bag-info " + Path("scans.bag") + " --json");
  ASSERT_EQ(ros1.code, 0) << ros1.err;
  const auto expected = nlohmann::json::parse(ros1.out);
  // A byte of scans_zstd.mcap's summary section flipped (its CRC then fails): read by a scan.
  std::string damaged = Slurp(Path("scans_zstd.mcap"));
  const size_t in_summary = damaged.size() - 37 - 20;  // footer + magic: the last 37 bytes
  damaged[in_summary] = static_cast<char>(damaged[in_summary] ^ 0x01);
  std::ofstream(Path("summary_damaged.mcap"), std::ios::binary) << damaged;
  // The summary answers for a chunked MCAP file; a file without chunk indexes (its transforms
  // can only be found by a scan), a damaged summary and SQLite are scanned. The same answer.
  const std::map<std::string, bool> summary_used = {{"scans_zstd.mcap", true},       {"scans_none_flat.mcap", false},
                                                    {"summary_damaged.mcap", false}, {"scans.db3", false},
                                                    {"split", false}};
  for (const auto& [bag, used] : summary_used) {
    const CliRun run = Cairn(std::string("bag-info ") + Path(bag) + " --json");
    ASSERT_EQ(run.code, 0) << bag << ": " << run.err;
    const auto info = nlohmann::json::parse(run.out);
    EXPECT_EQ(info["summary_used"], used) << bag;
    EXPECT_EQ(info["storage"], bag.find(".mcap") != std::string::npos ? "mcap" : "sqlite3") << bag;
    EXPECT_EQ(info["messages"], expected["messages"]) << bag;
    EXPECT_NEAR(info["start"].get<double>(), expected["start"].get<double>(), 1e-9) << bag;
    EXPECT_NEAR(info["end"].get<double>(), expected["end"].get<double>(), 1e-9) << bag;
    ASSERT_EQ(info["topics"].size(), expected["topics"].size()) << bag;
    for (const auto& [topic, t] : expected["topics"].items()) {
      EXPECT_EQ(info["topics"][topic]["messages"], t["messages"]) << bag << " " << topic;
      EXPECT_EQ(info["topics"][topic]["serialization"], "cdr") << bag << " " << topic;
    }
    EXPECT_EQ(info["topics"]["/points"]["type"], "sensor_msgs/msg/PointCloud2");
    EXPECT_EQ(info["tf_tree"], expected["tf_tree"]) << bag;
    EXPECT_EQ(info.contains("files"), bag == "split") << bag;
  }
  const CliRun text = Cairn("bag-info " + Path("scans_zstd.mcap"));
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("Storage id:        mcap"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("Topic: /points | Type: sensor_msgs/msg/PointCloud2 | Count: 21 | Serialization Format: cdr"),
            std::string::npos)
      << text.out;
}

TEST_F(McapBag, ATruncatedDamagedOrUnknownlyCompressedFileIsAClearError) {
  const std::string whole = Slurp(Path("scans_zstd.mcap"));
  // Cut inside the data section: an error naming the file (a sequential read never reaches the
  // DataEnd record).
  for (const size_t keep : {size_t{0}, size_t{5}, size_t{8}, size_t{30}, whole.size() / 2}) {
    std::ofstream(Path("cut.mcap"), std::ios::binary) << whole.substr(0, keep);
    const CliRun run = Cairn("build-map " + Path("cut.mcap") + " --out " + Path("cut.bt") + " --quiet");
    EXPECT_EQ(run.code, 1) << keep << " bytes: " << run.err;
    EXPECT_NE(run.err.find("cut.mcap"), std::string::npos) << keep << " bytes: " << run.err;
  }
  // Cut inside the summary section or footer: the data section is whole, and so is the map.
  {
    std::ofstream(Path("cut.mcap"), std::ios::binary) << whole.substr(0, whole.size() - 30);
    const CliRun cut = Cairn("build-map " + Path("cut.mcap") + " --out " + Path("cut.bt") + " --quiet");
    const CliRun full = Cairn("build-map " + Path("scans_zstd.mcap") + " --out " + Path("full.bt") + " --quiet");
    ASSERT_EQ(cut.code, 0) << cut.err;
    ASSERT_EQ(full.code, 0) << full.err;
    EXPECT_TRUE(Slurp(Path("cut.bt")) == Slurp(Path("full.bt")));
  }
  // A flipped byte inside an uncompressed chunk: its CRC says so.
  std::string flipped = Slurp(Path("scans_none.mcap"));
  flipped[flipped.size() / 3] = static_cast<char>(flipped[flipped.size() / 3] ^ 0x20);
  std::ofstream(Path("flipped.mcap"), std::ios::binary) << flipped;
  CliRun run = Cairn("build-map " + Path("flipped.mcap") + " --out " + Path("f.bt") + " --quiet");
  EXPECT_EQ(run.code, 1) << run.err;
  EXPECT_NE(run.err.find("CRC does not match"), std::string::npos) << run.err;
  // A compression nobody knows: the chunk's compression string, same length.
  std::string unknown = whole;
  const size_t at = unknown.find("zstd");
  ASSERT_NE(at, std::string::npos);
  unknown.replace(at, 4, "zstx");
  std::ofstream(Path("unknown.mcap"), std::ios::binary) << unknown;
  run = Cairn("build-map " + Path("unknown.mcap") + " --out " + Path("u.bt") + " --quiet");
  EXPECT_EQ(run.code, 1) << run.err;
  EXPECT_NE(run.err.find("chunk compression 'zstx' is not supported"), std::string::npos) << run.err;
}

TEST_F(McapBag, ASqliteFileThatIsNoBagIsAClearError) {
  std::ofstream(Path("garbage.db3"), std::ios::binary) << "not a database at all";
  CliRun run = Cairn("build-map " + Path("garbage.db3") + " --out " + Path("g.bt") + " --quiet");
  EXPECT_EQ(run.code, 1) << run.err;
  EXPECT_NE(run.err.find("garbage.db3"), std::string::npos) << run.err;
  ASSERT_EQ(std::system(("/usr/bin/python3 -c \"import sqlite3; sqlite3.connect('" + Path("other.db3") +
                         "').execute('CREATE TABLE t(x)')\"").c_str()),
            0);
  run = Cairn("build-map " + Path("other.db3") + " --out " + Path("g.bt") + " --quiet");
  EXPECT_EQ(run.code, 1) << run.err;
  EXPECT_NE(run.err.find("not a rosbag2 SQLite bag"), std::string::npos) << run.err;
}

// A bag directory's metadata.yaml naming a file that is missing, a file outside the directory, or
// files compressed whole: clear errors naming the problem.
TEST_F(McapBag, ABagDirectoryWithAMissingOrCompressedFileIsAClearError) {
  const std::string metadata = Slurp(Path("split/metadata.yaml"));
  const auto variant = [&](const std::string& name, const std::string& from, const std::string& to) {
    fs::create_directories(Path(name));
    for (const char* f : {"split_0.db3", "split_1.db3"}) fs::copy_file(Path(std::string("split/") + f), Path(name + "/" + f));
    std::string text = metadata;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    std::ofstream(Path(name + "/metadata.yaml")) << text;
    return Cairn("build-map " + Path(name) + " --out " + Path(name + ".bt") + " --quiet");
  };
  CliRun run = variant("missing", "- split_1.db3", "- split_2.db3");
  EXPECT_EQ(run.code, 1);
  EXPECT_NE(run.err.find("names split_2.db3, which is missing"), std::string::npos) << run.err;
  run = variant("outside", "- split_1.db3", "- ../scans.db3");
  EXPECT_EQ(run.code, 1);
  EXPECT_NE(run.err.find("lies outside the bag directory"), std::string::npos) << run.err;
  run = variant("compressed", "compression_format: \"\"", "compression_format: zstd");
  EXPECT_EQ(run.code, 1);
  EXPECT_NE(run.err.find("ros2 bag decompress"), std::string::npos) << run.err;
}

// The CDR decoder checks a sequence's length against the bytes left before allocating it.
TEST_F(McapBag, AnAbsurdCdrLengthIsRefusedNotAllocated) {
  std::string cloud;
  ASSERT_TRUE(detail::ScanMcap(Path("scans_none_flat.mcap"), [&](const detail::McapChannel& c, const detail::McapSchema*,
                                                                  const detail::McapMessage& m) {
                if (c.topic == "/points" && cloud.empty()) cloud.assign(reinterpret_cast<const char*>(m.data), m.size);
                return Status();
              }).ok());
  ASSERT_FALSE(cloud.empty());
  auto good = detail::DecodeRos2PointCloud2(reinterpret_cast<const uint8_t*>(cloud.data()), cloud.size());
  ASSERT_TRUE(good) << good.message();
  ASSERT_EQ(good->bytes.size(), 1500u * 12);
  // row_step (18000, little-endian), then the data's length (18000 too), then the data: the
  // length made 0xfffffff0.
  const uint32_t n = 18000;
  const std::string twice = std::string(reinterpret_cast<const char*>(&n), 4) + std::string(reinterpret_cast<const char*>(&n), 4);
  const size_t at = cloud.find(twice);
  ASSERT_NE(at, std::string::npos);
  std::string absurd = cloud;
  const uint32_t huge = 0xfffffff0u;
  std::memcpy(&absurd[at + 4], &huge, 4);
  auto bad = detail::DecodeRos2PointCloud2(reinterpret_cast<const uint8_t*>(absurd.data()), absurd.size());
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.message().find("data declares 4294967280 elements"), std::string::npos) << bad.message();
  auto cut = detail::DecodeRos2PointCloud2(reinterpret_cast<const uint8_t*>(cloud.data()), cloud.size() / 2);
  EXPECT_FALSE(cut);
}

}  // namespace
}  // namespace cairn::bags
