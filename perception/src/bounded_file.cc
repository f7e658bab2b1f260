#include "cairn/perception/bounded_file.h"

#include "cairn/geometry/polygon.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <sstream>

namespace cairn::perception {
namespace {

// Closes a descriptor on every path out.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

// O_NONBLOCK: opening a FIFO with no writer must not block. Regular files ignore the flag.
Status OpenRegular(const std::string& path, size_t max_bytes, Fd* fd, size_t* size) {
  fd->fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd->fd < 0) return Error{"cannot open " + path + ": " + std::strerror(errno)};
  struct stat st {};
  if (::fstat(fd->fd, &st) != 0) return Error{"cannot stat " + path + ": " + std::strerror(errno)};
  if (!S_ISREG(st.st_mode)) return Error{path + " is not a regular file (a FIFO, device or directory is never read)"};
  if (static_cast<uint64_t>(st.st_size) > max_bytes)
    return Error{path + " is " + std::to_string(st.st_size) + " bytes; the limit is " + std::to_string(max_bytes)};
  *size = static_cast<size_t>(st.st_size);
  return Status();
}

// A cursor over a stream that refuses to read past what the file holds.
class Walker {
 public:
  Walker(FILE* f, size_t size) : f_(f), left_(size) {}
  bool Read(void* out, size_t n) {
    if (n > left_) return false;
    if (std::fread(out, 1, n, f_) != n) return false;
    left_ -= n;
    return true;
  }
  // Read and dropped, not fseek'd: glibc's fseek drops the stdio buffer and makes a system call,
  // and the walk skips every 24-byte point (an lseek per point took 0.1 s on scan.dat's 88 k).
  bool Skip(size_t n) {
    if (n > left_) return false;
    char scratch[256];
    for (size_t left = n; left > 0;) {
      const size_t chunk = std::min(left, sizeof scratch);
      if (std::fread(scratch, 1, chunk, f_) != chunk) return false;
      left -= chunk;
    }
    left_ -= n;
    return true;
  }
  size_t left() const { return left_; }

 private:
  FILE* f_;
  size_t left_;
};

// octomath::Vector3 / Quaternion binary: uint32 count, then that many doubles.
bool VectorField(Walker& w, uint32_t expected) {
  uint32_t n = 0;
  if (!w.Read(&n, 4) || n != expected) return false;
  return w.Skip(size_t{expected} * 8);
}

bool Pose(Walker& w) { return VectorField(w, 3) && VectorField(w, 4); }

// OctoMap's tree readers recurse on what the stream says with no depth limit, and keep recursing
// after the stream fails (the child bits keep their last value): a truncated or crafted stream
// overflows the stack. These walks mirror the two encodings byte for byte, bounded by the tree
// depth, before OctoMap reads anything.
constexpr int kTreeDepth = 16;

// .bt (OccupancyOcTreeBase::readBinaryNode): 2 bytes per inner node, 2 bits per child
// ((1,0) free leaf, (0,1) occupied leaf, (1,1) inner), then the inner children in order.
bool WalkBinaryNode(const std::string& b, size_t* pos, int depth, uint64_t* nodes) {
  if (b.size() - *pos < 2) return false;
  const uint8_t bytes[2] = {static_cast<uint8_t>(b[*pos]), static_cast<uint8_t>(b[*pos + 1])};
  *pos += 2;
  int inner = 0;
  for (int i = 0; i < 8; ++i) {
    const int j = i % 4;
    const bool b0 = (bytes[i / 4] >> (2 * j)) & 1, b1 = (bytes[i / 4] >> (2 * j + 1)) & 1;
    if (b0 || b1) ++*nodes;
    if (b0 && b1) ++inner;
  }
  if (inner > 0 && depth + 1 >= kTreeDepth) return false;  // below depth 16 there are only leaves
  for (int k = 0; k < inner; ++k)
    if (!WalkBinaryNode(b, pos, depth + 1, nodes)) return false;
  return true;
}

// .ot (OcTreeBaseImpl::readNodesRecurs): a float value and one byte of child-exists bits per
// node, then every child in order.
bool WalkFullNode(const std::string& b, size_t* pos, int depth, uint64_t* nodes) {
  if (b.size() - *pos < 5) return false;
  float value;
  std::memcpy(&value, b.data() + *pos, 4);
  const uint8_t children = static_cast<uint8_t>(b[*pos + 4]);
  *pos += 5;
  ++*nodes;
  if (!std::isfinite(value)) return false;
  if (children != 0 && depth >= kTreeDepth) return false;
  for (int i = 0; i < 8; ++i)
    if (((children >> i) & 1) && !WalkFullNode(b, pos, depth + 1, nodes)) return false;
  return true;
}

}  // namespace

Status CheckRegularFile(const std::string& path, size_t max_bytes) {
  Fd fd;
  size_t size = 0;
  return OpenRegular(path, max_bytes, &fd, &size);
}

Result<std::string> ReadRegularFile(const std::string& path, size_t max_bytes) {
  Fd fd;
  size_t size = 0;
  CAIRN_RETURN_IF_ERROR(OpenRegular(path, max_bytes, &fd, &size));
  std::string out(size, '\0');
  size_t got = 0;
  while (got < size) {
    const ssize_t n = ::read(fd.fd, out.data() + got, size - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      return Error{"cannot read " + path + " (" + std::to_string(got) + " of " + std::to_string(size) + " bytes)"};
    }
    got += static_cast<size_t>(n);
  }
  return out;
}

Status CheckScanGraphFile(const std::string& path) {
  Fd fd;
  size_t size = 0;
  CAIRN_RETURN_IF_ERROR(OpenRegular(path, kMaxInputFileBytes, &fd, &size));
  std::unique_ptr<FILE, int (*)(FILE*)> f(::fdopen(fd.fd, "rb"), std::fclose);
  if (!f) return Error{"cannot read " + path};
  fd.fd = -1;  // owned by the FILE now
  static char buffer[1 << 16];
  std::setvbuf(f.get(), buffer, _IOFBF, sizeof buffer);
  Walker w(f.get(), size);
  const std::string what = path + " is not a complete OctoMap ScanGraph: ";
  uint32_t nodes = 0;
  if (!w.Read(&nodes, 4)) return Error{what + "no node count"};
  for (uint32_t i = 0; i < nodes; ++i) {
    uint32_t points = 0;
    if (!w.Read(&points, 4)) return Error{what + "scan " + std::to_string(i) + " has no point count"};
    // Each point is a Vector3 record of 28 bytes; the count must fit before any is read.
    if (uint64_t{points} * 28 > w.left())
      return Error{what + "scan " + std::to_string(i) + " claims " + std::to_string(points) + " points but " +
             std::to_string(w.left()) + " bytes remain"};
    for (uint32_t k = 0; k < points; ++k)
      if (!VectorField(w, 3)) return Error{what + "scan " + std::to_string(i) + " point " + std::to_string(k) + " is malformed"};
    if (!Pose(w) || !w.Skip(4)) return Error{what + "scan " + std::to_string(i) + " has no complete pose and id"};
  }
  uint32_t edges = 0;
  if (!w.Read(&edges, 4)) return Error{what + "truncated after " + std::to_string(nodes) + " scans (no edge count)"};
  for (uint32_t e = 0; e < edges; ++e)
    if (!w.Skip(8) || !Pose(w) || !w.Skip(8)) return Error{what + "edge " + std::to_string(e) + " is truncated"};
  if (w.left() != 0) return Error{what + std::to_string(w.left()) + " unexpected bytes after the last edge"};
  return Status();
}

Status CheckOctreeHeader(const std::string& bytes) {
  std::istringstream s(bytes);
  std::string line;
  if (!std::getline(s, line) || line.rfind("# Octomap OcTree", 0) != 0)
    return Error{std::string("not an OctoMap tree: the first line is not \"# Octomap OcTree ...\"")};
  const bool binary = line.rfind("# Octomap OcTree binary file", 0) == 0;
  bool has_res = false, has_size = false, data = false;
  double res = 0;
  uint64_t nodes = 0;
  std::string id;
  for (int lines = 0; lines < 64 && std::getline(s, line); ++lines) {
    if (!line.empty() && line[0] == '#') continue;
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "data") {
      data = true;
      break;
    }
    if (key == "id") {
      ls >> id;
    } else if (key == "res") {
      has_res = static_cast<bool>(ls >> res);
    } else if (key == "size") {
      long long n = -1;
      has_size = static_cast<bool>(ls >> n) && n >= 0;
      nodes = has_size ? static_cast<uint64_t>(n) : 0;
    } else {
      return Error{"OctoMap tree header: unknown line \"" + line.substr(0, 60) + "\""};
    }
  }
  if (!data) return Error{std::string("OctoMap tree header has no \"data\" line within 64 lines")};
  if (!binary && id != "OcTree") return Error{"only OcTree maps are read, not \"" + id.substr(0, 40) + "\""};
  if (!has_res || !std::isfinite(res) || !(res >= 1e-4 && res <= 1e4))
    return Error{"OctoMap tree header: resolution must be in [1e-4, 1e4] m, got " + geometry::FullPrecision(res)};
  if (!has_size) return Error{"OctoMap tree header has no size line"};
  // OctoMap skips from "data" to the end of its line and reads the tree after it: with no newline
  // it reads a failed stream, whose bytes are uninitialised stack, and can recurse until the stack
  // overflows (a fuzz finding). So the data line must end, and the tree start, inside the file.
  if (s.eof()) return Error{std::string("OctoMap tree header: the \"data\" line does not end (no newline before the tree)")};
  const auto at = s.tellg();
  if (at < 0) return Error{std::string("OctoMap tree header: no tree data after the \"data\" line")};
  if (nodes == 0) return Status();  // an empty tree carries no data
  size_t pos = static_cast<size_t>(at);
  uint64_t walked = binary ? 1 : 0;  // a .bt stream does not encode its root
  const bool whole = binary ? WalkBinaryNode(bytes, &pos, 0, &walked) : WalkFullNode(bytes, &pos, 0, &walked);
  if (!whole)
    return Error{std::string("OctoMap tree data is truncated or malformed (a node past the end of the file, deeper than ") +
           std::to_string(kTreeDepth) + " levels, or a non-finite value)"};
  if (walked != nodes)
    return Error{"OctoMap tree header says " + std::to_string(nodes) + " nodes but the data holds " + std::to_string(walked)};
  return Status();
}

}  // namespace cairn::perception
