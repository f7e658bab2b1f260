#include "ros2_files.h"

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "db3_reader.h"
#include "mcap_reader.h"

namespace cairn::bags {
bool IsDb3Path(const std::string& path);
}

namespace cairn::bags::detail {
namespace {

struct OwnedMessage {
  std::string topic, type, encoding;
  std::vector<uint8_t> data;
  uint64_t log_time = 0;
};

// One file read by its own thread into a short queue.
class FileStream {
 public:
  explicit FileStream(std::string path) : path_(std::move(path)), reader_([this] { Read(); }) {}
  ~FileStream() {
    {
      std::lock_guard<std::mutex> hold(m_);
      stop_ = true;
    }
    changed_.notify_all();
    reader_.join();
  }
  /// The next message, or nullopt at the file's end (or its error: status()).
  std::optional<OwnedMessage> Pop() {
    std::unique_lock<std::mutex> hold(m_);
    changed_.wait(hold, [&] { return !queue_.empty() || done_; });
    if (queue_.empty()) return std::nullopt;
    OwnedMessage m = std::move(queue_.front());
    queue_.pop_front();
    changed_.notify_all();
    return m;
  }
  Status status() {
    std::lock_guard<std::mutex> hold(m_);
    return status_;
  }

 private:
  void Read() {
    const Status read = ForEachMessage(path_, [&](const Ros2Message& m) -> Status {
      OwnedMessage owned{m.topic, m.type, m.encoding, std::vector<uint8_t>(m.data, m.data + m.size), m.log_time};
      std::unique_lock<std::mutex> hold(m_);
      changed_.wait(hold, [&] { return queue_.size() < kMergeQueue || stop_; });
      if (stop_) return Error{"stopped"};
      queue_.push_back(std::move(owned));
      changed_.notify_all();
      return Status();
    });
    std::lock_guard<std::mutex> hold(m_);
    if (!stop_) status_ = read;
    done_ = true;
    changed_.notify_all();
  }

  const std::string path_;
  std::mutex m_;
  std::condition_variable changed_;
  std::deque<OwnedMessage> queue_;
  bool stop_ = false, done_ = false;
  Status status_;
  std::thread reader_;  // last: it starts once the members above exist
};

}  // namespace

Status ForEachMessage(const std::string& path, const Ros2Visitor& visit) {
  if (IsDb3Path(path))
    return ForEachDb3Message(path, [&](const Db3Message& m) {
      return visit({m.topic, m.type, m.encoding, m.data, m.size, m.log_time});
    });
  static const std::string kNoSchema = "(no schema)";
  return ScanMcap(path, [&](const McapChannel& c, const McapSchema* schema, const McapMessage& m) {
    return visit({c.topic, schema ? schema->name : kNoSchema, c.message_encoding, m.data, m.size, m.log_time});
  });
}

Status ForEachMessageInLogTimeOrder(const std::vector<std::string>& paths, const Ros2Visitor& visit) {
  if (paths.size() == 1) return ForEachMessage(paths[0], visit);
  std::vector<std::unique_ptr<FileStream>> files;
  std::vector<std::optional<OwnedMessage>> heads;
  for (const auto& p : paths) {
    files.push_back(std::make_unique<FileStream>(p));
    heads.push_back(files.back()->Pop());
  }
  for (;;) {
    std::optional<size_t> next;
    for (size_t i = 0; i < heads.size(); ++i)
      if (heads[i] && (!next || heads[i]->log_time < heads[*next]->log_time)) next = i;
    if (!next) break;
    const OwnedMessage& m = *heads[*next];
    CAIRN_RETURN_IF_ERROR(visit({m.topic, m.type, m.encoding, m.data.data(), m.data.size(), m.log_time}));
    heads[*next] = files[*next]->Pop();
  }
  for (auto& f : files) CAIRN_RETURN_IF_ERROR(f->status());
  return Status();
}

}  // namespace cairn::bags::detail
