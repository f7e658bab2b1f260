// ReadRos1Bags and Ros1BagInfo in a child process (ros1_bag.h says why): the child reads the bags
// with rosbag_storage and writes what it found down a pipe as frames; this process turns the
// frames back into samples for the sink and the report. A child that dies (a signal) or stops
// short is an error naming the bags; this process is never taken down with it.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "cairn/bags/ros1_bag.h"

namespace cairn::bags {
namespace {

// Frames: one tag byte, then the fields in order. Strings are a u64 length and bytes.
constexpr char kScanFrame = 'S', kReportFrame = 'R', kInfoFrame = 'I', kErrorFrame = 'E';
// A frame field past these is a fault of the child (never of a bag): refused, not allocated.
constexpr uint64_t kMaxString = 1 << 20, kMaxCount = 100'000'000;

class Writer {
 public:
  explicit Writer(FILE* out) : out_(out) {}
  void Tag(char t) { Raw(&t, 1); }
  void U64(uint64_t v) { Raw(&v, sizeof v); }
  void I64(int64_t v) { Raw(&v, sizeof v); }
  void F64(double v) { Raw(&v, sizeof v); }
  void Str(const std::string& s) {
    U64(s.size());
    Raw(s.data(), s.size());
  }
  bool ok() const { return ok_; }
  void Flush() { ok_ = ok_ && std::fflush(out_) == 0; }

  void Raw(const void* p, size_t n) { ok_ = ok_ && std::fwrite(p, 1, n, out_) == n; }

 private:
  FILE* out_;
  bool ok_ = true;
};

class Reader {
 public:
  explicit Reader(FILE* in) : in_(in) {}
  bool Tag(char* t) { return Raw(t, 1); }
  bool U64(uint64_t* v) { return Raw(v, sizeof *v); }
  bool I64(int64_t* v) { return Raw(v, sizeof *v); }
  bool F64(double* v) { return Raw(v, sizeof *v); }
  bool Count(uint64_t* n) { return U64(n) && *n <= kMaxCount; }
  bool Str(std::string* s) {
    uint64_t n;
    if (!U64(&n) || n > kMaxString) return false;
    s->resize(n);
    return Raw(s->data(), n);
  }
  bool Raw(void* p, size_t n) { return std::fread(p, 1, n, in_) == n; }

 private:
  FILE* in_;
};

void WriteTopic(Writer& w, const std::string& name, const TopicReport& t) {
  w.Str(name), w.Str(t.type);
  for (int64_t v : {t.messages, t.used, t.points, t.nonfinite_points, t.no_return_beams, t.invalid_beams,
                    t.z_filtered_points, t.ground_points})
    w.I64(v);
  w.U64(t.skipped.size());
  for (const auto& [why, n] : t.skipped) w.Str(why), w.I64(n);
  w.F64(t.first_stamp), w.F64(t.last_stamp);
}

bool ReadTopic(Reader& r, BagReport* report) {
  std::string name;
  TopicReport t;
  uint64_t skipped;
  if (!r.Str(&name) || !r.Str(&t.type)) return false;
  for (int64_t* v : {&t.messages, &t.used, &t.points, &t.nonfinite_points, &t.no_return_beams, &t.invalid_beams,
                     &t.z_filtered_points, &t.ground_points})
    if (!r.I64(v)) return false;
  if (!r.Count(&skipped)) return false;
  for (uint64_t i = 0; i < skipped; ++i) {
    std::string why;
    int64_t n;
    if (!r.Str(&why) || !r.I64(&n)) return false;
    t.skipped[why] = n;
  }
  if (!r.F64(&t.first_stamp) || !r.F64(&t.last_stamp)) return false;
  report->topics[name] = std::move(t);
  return true;
}

void WriteReport(Writer& w, const BagReport& b) {
  w.Tag(kReportFrame);
  w.Str(b.fixed_frame), w.Str(b.fixed_frame_reason);
  w.I64(b.tf_transforms), w.I64(b.tf_static_transforms), w.I64(b.messages);
  w.U64(b.topics.size());
  for (const auto& [name, t] : b.topics) WriteTopic(w, name, t);
  w.U64(b.other_topics.size());
  for (const auto& [topic, type] : b.other_topics) w.Str(topic), w.Str(type);
}

bool ReadReport(Reader& r, BagReport* b) {
  uint64_t n;
  if (!r.Str(&b->fixed_frame) || !r.Str(&b->fixed_frame_reason) || !r.I64(&b->tf_transforms) ||
      !r.I64(&b->tf_static_transforms) || !r.I64(&b->messages) || !r.Count(&n))
    return false;
  for (uint64_t i = 0; i < n; ++i)
    if (!ReadTopic(r, b)) return false;
  if (!r.Count(&n)) return false;
  for (uint64_t i = 0; i < n; ++i) {
    std::string topic, type;
    if (!r.Str(&topic) || !r.Str(&type)) return false;
    b->other_topics[topic] = type;
  }
  return true;
}

void WriteScan(Writer& w, const PlacedScan& s) {
  w.Tag(kScanFrame);
  w.Str(s.topic), w.F64(s.stamp);
  for (int i = 0; i < 3; ++i) w.F64(s.p_WS_W[i]);
  w.F64(s.max_range);
  w.U64(s.p_W.size());
  w.Raw(s.p_W.data(), s.p_W.size() * sizeof(Eigen::Vector3d));
  w.U64(s.ground);
  w.U64(s.cone ? 1 : 0);
  if (s.cone) {
    for (int i = 0; i < 3; ++i) w.F64(s.cone->axis_W[i]);
    w.F64(s.cone->range), w.F64(s.cone->half_angle), w.U64(s.cone->no_detection ? 1 : 0);
  }
}

bool ReadScan(Reader& r, PlacedScan* s) {
  uint64_t n;
  if (!r.Str(&s->topic) || !r.F64(&s->stamp)) return false;
  for (int i = 0; i < 3; ++i)
    if (!r.F64(&s->p_WS_W[i])) return false;
  if (!r.F64(&s->max_range) || !r.Count(&n)) return false;
  s->p_W.resize(n);
  if (!r.Raw(s->p_W.data(), n * sizeof(Eigen::Vector3d))) return false;
  uint64_t ground, has_cone, no_detection;
  if (!r.U64(&ground) || ground > n) return false;
  s->ground = static_cast<size_t>(ground);
  if (!r.U64(&has_cone) || has_cone > 1) return false;
  s->cone.reset();
  if (has_cone == 0) return true;
  PlacedCone c;
  for (int i = 0; i < 3; ++i)
    if (!r.F64(&c.axis_W[i])) return false;
  if (!r.F64(&c.range) || !r.F64(&c.half_angle) || !r.U64(&no_detection) || no_detection > 1) return false;
  c.no_detection = no_detection == 1;
  s->cone = c;
  return true;
}

void WriteInfo(Writer& w, const BagInfo& info) {
  w.Tag(kInfoFrame);
  w.Str(info.path), w.I64(info.bytes), w.I64(info.messages), w.F64(info.start), w.F64(info.end);
  w.U64(info.topics.size());
  for (const auto& [topic, t] : info.topics) w.Str(topic), w.Str(t.type), w.I64(t.messages);
  w.U64(info.tf_tree.size());
  for (const auto& e : info.tf_tree) w.Str(e.parent), w.Str(e.child), w.I64(e.is_static ? 1 : 0), w.I64(e.samples);
}

bool ReadInfo(Reader& r, BagInfo* info) {
  uint64_t n;
  info->storage = "rosbag";  // the child reads ROS 1 bags only
  if (!r.Str(&info->path) || !r.I64(&info->bytes) || !r.I64(&info->messages) || !r.F64(&info->start) ||
      !r.F64(&info->end) || !r.Count(&n))
    return false;
  for (uint64_t i = 0; i < n; ++i) {
    std::string topic;
    BagInfo::Topic t;
    if (!r.Str(&topic) || !r.Str(&t.type) || !r.I64(&t.messages)) return false;
    info->topics[topic] = t;
  }
  if (!r.Count(&n)) return false;
  for (uint64_t i = 0; i < n; ++i) {
    BagInfo::Edge e;
    int64_t is_static;
    if (!r.Str(&e.parent) || !r.Str(&e.child) || !r.I64(&is_static) || !r.I64(&e.samples)) return false;
    e.is_static = is_static != 0;
    info->tf_tree.push_back(std::move(e));
  }
  return true;
}

std::string Names(const std::vector<std::string>& paths) {
  std::string names;
  for (const auto& p : paths) names += (names.empty() ? "" : ", ") + p;
  return names;
}

// Runs `child(Writer&)` in a child process and `parent(Reader&)` on its frames here. The child's
// exit status decides when the frames end early.
template <typename Child, typename Parent>
Status InChild(const std::vector<std::string>& paths, Child child, Parent parent) {
  int fds[2];
  if (::pipe(fds) != 0) return Error{"cannot read " + Names(paths) + ": pipe: " + std::strerror(errno)};
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]), ::close(fds[1]);
    return Error{"cannot read " + Names(paths) + ": fork: " + std::strerror(errno)};
  }
  if (pid == 0) {
    ::close(fds[0]);
    FILE* out = ::fdopen(fds[1], "w");
    if (!out) ::_exit(2);
    Writer w(out);
    try {
      child(w);
    } catch (const std::exception& e) {
      w.Tag(kErrorFrame), w.Str(Names(paths) + ": " + e.what());
    }
    w.Flush();
    ::_exit(w.ok() ? 0 : 3);  // no destructors or atexit handlers of the parent's objects
  }
  ::close(fds[1]);
  FILE* in = ::fdopen(fds[0], "r");
  Status result;
  bool finished = false;
  if (!in) {
    ::close(fds[0]);
    result = Error{"cannot read " + Names(paths) + ": fdopen: " + std::strerror(errno)};
  } else {
    Reader r(in);
    result = parent(r, &finished);
    std::fclose(in);  // a child still writing gets SIGPIPE
  }
  if (!finished) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!result.ok()) return result;
  if (WIFSIGNALED(status) && !finished)
    return Error{Names(paths) + ": the bag reader (rosbag_storage) died of signal " + std::to_string(WTERMSIG(status)) +
                 " (" + strsignal(WTERMSIG(status)) + ") on what is most likely a damaged bag"};
  if (!finished) return Error{Names(paths) + ": the bag reader stopped short (exit " +
                              std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")"};
  return Status();
}

}  // namespace

bool IsRos1BagPath(const std::string& path) {
  return path.size() > 4 && path.compare(path.size() - 4, 4, ".bag") == 0;
}

Result<BagReport> ReadRos1Bags(const std::vector<std::string>& paths, const BagOptions& options, const ScanSink& sink) {
  BagReport report;
  Status done = InChild(
      paths,
      [&](Writer& w) {
        auto read = ReadRos1BagsInProcess(paths, options, [&](const PlacedScan& s) {
          WriteScan(w, s);
          return w.ok() ? Status() : Status(Error{"the reading process stopped"});
        });
        if (read) WriteReport(w, *read);
        else w.Tag(kErrorFrame), w.Str(read.message());
      },
      [&](Reader& r, bool* finished) -> Status {
        PlacedScan scan;
        for (char tag; r.Tag(&tag);) {
          if (tag == kScanFrame) {
            if (!ReadScan(r, &scan)) break;
            CAIRN_RETURN_IF_ERROR(sink(scan));
          } else if (tag == kReportFrame) {
            *finished = ReadReport(r, &report);
            return Status();
          } else if (tag == kErrorFrame) {
            std::string message;
            *finished = r.Str(&message);
            return Error{message};
          } else {
            break;
          }
        }
        return Status();
      });
  if (!done.ok()) return done.error();
  return report;
}

Result<BagInfo> Ros1BagInfo(const std::string& path) {
  BagInfo info;
  Status done = InChild(
      {path},
      [&](Writer& w) {
        auto read = Ros1BagInfoInProcess(path);
        if (read) WriteInfo(w, *read);
        else w.Tag(kErrorFrame), w.Str(read.message());
      },
      [&](Reader& r, bool* finished) -> Status {
        char tag;
        if (!r.Tag(&tag)) return Status();
        if (tag == kInfoFrame) {
          *finished = ReadInfo(r, &info);
          return Status();
        }
        std::string message;
        if (tag == kErrorFrame && r.Str(&message)) {
          *finished = true;
          return Error{message};
        }
        return Status();
      });
  if (!done.ok()) return done.error();
  return info;
}

}  // namespace cairn::bags
