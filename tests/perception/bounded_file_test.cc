// Files a user or a request names are read without trusting them (Hostile input, item 3).
#include "cairn/perception/bounded_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <sstream>

#include "cairn/perception/world_model.h"

namespace cairn::perception {
namespace {

const std::string kData = std::string(CAIRN_SOURCE_DIR) + "/data/external/octomap/";

std::string Temp(const std::string& name) { return ::testing::TempDir() + "/bf_" + std::to_string(getpid()) + "_" + name; }

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void Write(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

TEST(BoundedFileTest, RefusesFifosDevicesDirectoriesAndOversizedFiles) {
  const std::string fifo = Temp("fifo");
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string error;
  error = ReadRegularFile(fifo, 1 << 20).message();  // returns at once: no writer is awaited
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("not a regular file"), std::string::npos) << error;
  error = ReadRegularFile("/dev/zero", 1 << 20).message();
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("not a regular file"), std::string::npos) << error;
  EXPECT_FALSE(ReadRegularFile(::testing::TempDir(), 1 << 20).ok());
  const std::string small = Temp("small");
  Write(small, "0123456789");
  error = ReadRegularFile(small, 9).message();
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("the limit is 9"), std::string::npos) << error;
  auto ok = ReadRegularFile(small, 10);
  ASSERT_TRUE(ok) << ok.message();
  EXPECT_EQ(*ok, "0123456789");
  std::string map_error;
  map_error = WorldModel::Read(fifo).message();
  EXPECT_FALSE(map_error.empty());
  EXPECT_NE(map_error.find("not a regular file"), std::string::npos) << map_error;
  ::unlink(fifo.c_str());
}

// OctoMap's reader asserts (`pc_size == this->size()`) on a truncated ScanGraph; every prefix
// of the bundled graph is refused by the walk instead, and the whole file passes it.
TEST(BoundedFileTest, ScanGraphWalkAcceptsTheBundledGraphAndRefusesEveryTruncation) {
  const std::string whole = Slurp(kData + "spherical_scan.graph");
  ASSERT_GT(whole.size(), 1000u);
  EXPECT_TRUE(CheckScanGraphFile(kData + "spherical_scan.graph").ok());
  const std::string cut = Temp("cut.graph");
  for (size_t n : {size_t{0}, size_t{3}, size_t{8}, size_t{100}, whole.size() / 2, whole.size() - 70, whole.size() - 1}) {
    Write(cut, whole.substr(0, n));
    const auto e = CheckScanGraphFile(cut);
    ASSERT_FALSE(e.ok()) << "prefix of " << n << " bytes accepted";
    EXPECT_NE(e.message().find("not a complete OctoMap ScanGraph"), std::string::npos) << e.message();
  }
  // A point count far larger than the file: refused before anything is reserved.
  std::string huge = whole;
  const uint32_t claim = 0x7fffffff;
  std::memcpy(&huge[4], &claim, 4);
  Write(cut, huge);
  const auto e = CheckScanGraphFile(cut);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.message().find("claims 2147483647 points"), std::string::npos) << e.message();
  WorldModel model(0.1);
  std::string error;
  Write(cut, whole.substr(0, whole.size() / 2));
  error = model.InsertScanGraph(cut, -1, false, nullptr).message();
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("not a complete OctoMap ScanGraph"), std::string::npos) << error;
}

TEST(BoundedFileTest, OctreeHeadersAreCheckedBeforeOctoMapReadsThem) {
  const std::string bt = Slurp(kData + "geb079.bt");
  EXPECT_TRUE(CheckOctreeHeader(bt).ok());
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = bt;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  const std::string res = bt.substr(bt.find("res "), bt.find('\n', bt.find("res ")) - bt.find("res "));
  for (const std::string& bad : {replace(res, "res 0"), replace(res, "res nan"), replace(res, "res -1"),
                                 replace("data\n", "dat\n"), std::string("not a map"),
                                 bt.substr(0, bt.find("data\n") + 5) + "xy"}) {
    EXPECT_FALSE(CheckOctreeHeader(bad).ok()) << bad.substr(0, 120);
    EXPECT_FALSE(WorldModel::FromBinaryBytes(bad).ok());
  }
  auto map = WorldModel::Read(kData + "geb079.bt");
  ASSERT_TRUE(map) << map.message();
  // Fuzz finding (CI, file_reader): a "data" line with no newline. OctoMap skips to the end of the
  // line, reads the tree from a failed stream (uninitialised bytes) and could recurse until the
  // stack overflowed; the check used to pass it as an empty tree.
  const std::string unterminated = std::string("# Octomap OcTree binary file\nid OcTree\nsize 76\nres 0.5\ndata") +
                                   std::string("\x0c\x00\xc0\x03\x00\x03\x00\x40\xec\x00\x00\x00\x61", 13);
  const auto why = CheckOctreeHeader(unterminated);
  ASSERT_FALSE(why.ok());
  EXPECT_NE(why.message().find("does not end"), std::string::npos) << why.message();
  EXPECT_FALSE(WorldModel::FromBinaryBytes(unterminated).ok());
}

}  // namespace
}  // namespace cairn::perception
