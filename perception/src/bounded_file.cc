#include "cairn/perception/bounded_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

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
std::optional<std::string> OpenRegular(const std::string& path, size_t max_bytes, Fd* fd, size_t* size) {
  fd->fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd->fd < 0) return "cannot open " + path + ": " + std::strerror(errno);
  struct stat st {};
  if (::fstat(fd->fd, &st) != 0) return "cannot stat " + path + ": " + std::strerror(errno);
  if (!S_ISREG(st.st_mode)) return path + " is not a regular file (a FIFO, device or directory is never read)";
  if (static_cast<uint64_t>(st.st_size) > max_bytes)
    return path + " is " + std::to_string(st.st_size) + " bytes; the limit is " + std::to_string(max_bytes);
  *size = static_cast<size_t>(st.st_size);
  return std::nullopt;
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
  bool Skip(size_t n) {
    if (n > left_) return false;
    if (std::fseek(f_, static_cast<long>(n), SEEK_CUR) != 0) return false;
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

}  // namespace

std::optional<std::string> CheckRegularFile(const std::string& path, size_t max_bytes) {
  Fd fd;
  size_t size = 0;
  return OpenRegular(path, max_bytes, &fd, &size);
}

std::optional<std::string> ReadRegularFile(const std::string& path, size_t max_bytes, std::string* error) {
  Fd fd;
  size_t size = 0;
  if (auto e = OpenRegular(path, max_bytes, &fd, &size)) {
    *error = *e;
    return std::nullopt;
  }
  std::string out(size, '\0');
  size_t got = 0;
  while (got < size) {
    const ssize_t n = ::read(fd.fd, out.data() + got, size - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      *error = "cannot read " + path + " (" + std::to_string(got) + " of " + std::to_string(size) + " bytes)";
      return std::nullopt;
    }
    got += static_cast<size_t>(n);
  }
  return out;
}

std::optional<std::string> CheckScanGraphFile(const std::string& path) {
  Fd fd;
  size_t size = 0;
  if (auto e = OpenRegular(path, kMaxInputFileBytes, &fd, &size)) return e;
  std::unique_ptr<FILE, int (*)(FILE*)> f(::fdopen(fd.fd, "rb"), std::fclose);
  if (!f) return "cannot read " + path;
  fd.fd = -1;  // owned by the FILE now
  static char buffer[1 << 16];
  std::setvbuf(f.get(), buffer, _IOFBF, sizeof buffer);
  Walker w(f.get(), size);
  const std::string what = path + " is not a complete OctoMap ScanGraph: ";
  uint32_t nodes = 0;
  if (!w.Read(&nodes, 4)) return what + "no node count";
  for (uint32_t i = 0; i < nodes; ++i) {
    uint32_t points = 0;
    if (!w.Read(&points, 4)) return what + "scan " + std::to_string(i) + " has no point count";
    // Each point is a Vector3 record of 28 bytes; the count must fit before any is read.
    if (uint64_t{points} * 28 > w.left())
      return what + "scan " + std::to_string(i) + " claims " + std::to_string(points) + " points but " +
             std::to_string(w.left()) + " bytes remain";
    for (uint32_t k = 0; k < points; ++k)
      if (!VectorField(w, 3)) return what + "scan " + std::to_string(i) + " point " + std::to_string(k) + " is malformed";
    if (!Pose(w) || !w.Skip(4)) return what + "scan " + std::to_string(i) + " has no complete pose and id";
  }
  uint32_t edges = 0;
  if (!w.Read(&edges, 4)) return what + "truncated after " + std::to_string(nodes) + " scans (no edge count)";
  for (uint32_t e = 0; e < edges; ++e)
    if (!w.Skip(8) || !Pose(w) || !w.Skip(8)) return what + "edge " + std::to_string(e) + " is truncated";
  if (w.left() != 0) return what + std::to_string(w.left()) + " unexpected bytes after the last edge";
  return std::nullopt;
}

std::optional<std::string> CheckOctreeHeader(const std::string& bytes) {
  std::istringstream s(bytes);
  std::string line;
  if (!std::getline(s, line) || line.rfind("# Octomap OcTree", 0) != 0)
    return std::string("not an OctoMap tree: the first line is not \"# Octomap OcTree ...\"");
  bool has_res = false, has_size = false, data = false;
  double res = 0;
  uint64_t nodes = 0;
  for (int lines = 0; lines < 64 && std::getline(s, line); ++lines) {
    if (!line.empty() && line[0] == '#') continue;
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "data") {
      data = true;
      break;
    }
    if (key == "id") continue;
    if (key == "res") {
      has_res = static_cast<bool>(ls >> res);
    } else if (key == "size") {
      long long n = -1;
      has_size = static_cast<bool>(ls >> n) && n >= 0;
      nodes = has_size ? static_cast<uint64_t>(n) : 0;
    } else {
      return "OctoMap tree header: unknown line \"" + line.substr(0, 60) + "\"";
    }
  }
  if (!data) return std::string("OctoMap tree header has no \"data\" line within 64 lines");
  if (!has_res || !std::isfinite(res) || !(res >= 1e-4 && res <= 1e4))
    return "OctoMap tree header: resolution must be in [1e-4, 1e4] m, got " + std::to_string(res);
  const auto pos = s.tellg();
  const uint64_t left = pos < 0 ? 0 : bytes.size() - static_cast<size_t>(pos);
  // A node takes at least two bits in a .bt stream (more in .ot): 4 nodes per byte bounds both.
  if (has_size && nodes > 4 * left + 1)
    return "OctoMap tree header claims " + std::to_string(nodes) + " nodes but only " + std::to_string(left) +
           " data bytes follow";
  return std::nullopt;
}

}  // namespace cairn::perception
