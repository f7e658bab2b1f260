#pragma once
// Starts and stops a real cairnd for integration tests: fork/exec, stdout+stderr captured
// through a pipe, readiness taken from its "cairnd ready" line. Installed with the client
// library (cairn::testing::Server builds on it); Cairn's own tests use it too.
//
// A reader thread drains the pipe for the whole life of the process. Reading it only while
// waiting for a line is not enough: a server that logs more than the pipe holds (64 KiB) blocks
// in write() and stops answering — which is what made a restarted cairnd look "deaf" in the
// crash test. Each Start() begins a fresh transcript, so a restart waits for its own "ready".
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#if defined(__linux__)
#include <sys/prctl.h>
#endif
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace cairn::testing {

#if defined(CAIRND_PATH)
inline constexpr const char* kDefaultCairnd = CAIRND_PATH;  // Cairn's own tests: the built one
#elif defined(CAIRN_TESTING_CAIRND)
inline constexpr const char* kDefaultCairnd = CAIRN_TESTING_CAIRND;  // find_package(Cairn): installed
#else
inline constexpr const char* kDefaultCairnd = "cairnd";  // found on PATH
#endif

class CairndProcess {
 public:
  explicit CairndProcess(std::string executable = kDefaultCairnd) : executable_(std::move(executable)) {}
  CairndProcess(const CairndProcess&) = delete;
  CairndProcess& operator=(const CairndProcess&) = delete;
  ~CairndProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      pid_ = -1;
    }
    JoinReader();
  }

  /// Starts the executable with `args` and waits until it prints `ready_line` (cairnd's own by
  /// default; a helper process of a test or benchmark may print its own).
  bool Start(const std::vector<std::string>& args, std::chrono::milliseconds timeout,
             const std::string& ready_line = "cairnd ready") {
    if (pid_ > 0) return false;  // one process at a time
    JoinReader();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      output_.clear();
      eof_ = false;
    }
    int fds[2];
    if (pipe(fds) != 0) return false;
    const pid_t parent = getpid();
    pid_ = fork();
    if (pid_ == 0) {
#if defined(__linux__)
      // A test process that crashes must not leave its cairnd running (seen: one orphan per
      // SIGSEGV of a test process, each holding its DDS domain). SIGTERM, cairnd's clean stop,
      // when the thread that started it ends — start servers from the test's own thread.
      prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (getppid() != parent) _exit(127);  // the parent died before prctl took effect
#else
      (void)parent;
#endif
      dup2(fds[1], 1);
      dup2(fds[1], 2);
      close(fds[0]);
      close(fds[1]);
      std::vector<char*> argv;
      argv.push_back(const_cast<char*>(executable_.c_str()));
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execvp(executable_.c_str(), argv.data());
      _exit(127);
    }
    close(fds[1]);
    const int fd = fds[0];
    reader_ = std::thread([this, fd] {
      char buf[4096];
      for (;;) {
        const ssize_t n = read(fd, buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        std::lock_guard<std::mutex> lock(mutex_);
        if (n <= 0) {
          eof_ = true;
          changed_.notify_all();
          break;
        }
        output_.append(buf, static_cast<size_t>(n));
        changed_.notify_all();
      }
      close(fd);
    });
    return WaitForOutput(ready_line, timeout);
  }

  /// Waits until `needle` appears in this run's output (false on timeout or process exit).
  bool WaitForOutput(const std::string& needle, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait_for(lock, timeout, [&] { return output_.find(needle) != std::string::npos || eof_; });
    return output_.find(needle) != std::string::npos;
  }

  /// Sends `sig` and waits for exit; returns the exit code, or -1 on timeout / abnormal end.
  int Stop(int sig, std::chrono::milliseconds timeout) {
    if (pid_ <= 0) return -1;
    kill(pid_, sig);
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    int status = 0;
    while (std::chrono::steady_clock::now() < deadline) {
      const pid_t r = waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        pid_ = -1;
        JoinReader();  // the pipe closes with the process: all output is in
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1;
  }

  pid_t pid() const { return pid_; }
  std::string output() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return output_;
  }

 private:
  void JoinReader() {
    if (reader_.joinable()) reader_.join();
  }

  std::string executable_;
  pid_t pid_ = -1;
  std::thread reader_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::string output_;
  bool eof_ = false;
};

}  // namespace cairn::testing
