// The ROS 2 bag readers that are Cairn's own code (bags/): MCAP files (records, chunks and their
// compression, CRCs) and the CDR messages inside them, through the whole read: transforms into
// tf2, samples decoded and placed; bag-info with the summary section. The first byte picks MCAP
// (the rest is the file) or a bare CDR message of one of the types read (Range shares
// TFMessage's kind). (The ROS 1 reader, Debian's rosbag_storage, runs in a child process: its
// crashes are contained, not fuzzed here.)
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "cairn/bags/mcap_bag.h"
#include "ros2_messages.h"

namespace {
std::string ScratchFile(const uint8_t* data, size_t size) {
  const char* dir = std::getenv("TMPDIR");
  const std::string path = std::string(dir && *dir ? dir : "/tmp") + "/cairn_fuzz_" + std::to_string(::getpid()) + ".mcap";
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), size);
  return path;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const uint8_t kind = data[0] % 4;
  if (kind == 0) {
    const std::string path = ScratchFile(data + 1, size - 1);
    size_t points = 0;
    auto read = cairn::bags::ReadMcapBags({path}, {}, [&](const cairn::bags::PlacedScan& s) {
      for (const auto& p : s.p_W)
        if (!p.allFinite()) __builtin_trap();  // a placed point is finite, or the sample was refused
      points += s.p_W.size();
      return cairn::Status();
    });
    if (read) {
      int64_t counted = 0;
      for (const auto& [topic, t] : read->topics) counted += t.points;
      if (counted != static_cast<int64_t>(points)) __builtin_trap();
    }
    // The summary section's reader and the chunks it indexes (bag-info's fast path): an answer or
    // an error, never a crash, a hang or an unbounded allocation.
    (void)cairn::bags::Ros2BagInfo(path);
    ::unlink(path.c_str());
    return 0;
  }
  if (kind == 1) (void)cairn::bags::detail::DecodeRos2PointCloud2(data + 1, size - 1);
  if (kind == 2) (void)cairn::bags::detail::DecodeRos2LaserScan(data + 1, size - 1);
  if (kind == 3) {  // both on the same bytes: the corpus's kinds keep their meaning
    (void)cairn::bags::detail::DecodeRos2TfMessage(data + 1, size - 1);
    (void)cairn::bags::detail::DecodeRos2Range(data + 1, size - 1);
  }
  return 0;
}
