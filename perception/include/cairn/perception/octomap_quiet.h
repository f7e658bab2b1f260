#pragma once
// Silencing Debian's liboctomap, which is built with its debug messages on: readers and writers
// print "Reading binary octree type OcTree", "writing 12 nodes to output stream..." and " done."
// on the standard streams, where Cairn's commands print JSON. Used by the map (world_model.cc)
// and by the CLI's picture writers that build their own OcTree (render/).
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <streambuf>

namespace cairn::perception::detail_quiet {

// std::cout and std::cerr swallowed for an object's lifetime.
class QuietOctoMap {
 public:
  QuietOctoMap() : out_(std::cout.rdbuf(&null_)), err_(std::cerr.rdbuf(&null_)) {}
  ~QuietOctoMap() {
    std::cout.rdbuf(out_);
    std::cerr.rdbuf(err_);
  }
  QuietOctoMap(const QuietOctoMap&) = delete;
  QuietOctoMap& operator=(const QuietOctoMap&) = delete;

 private:
  struct NullBuffer : std::streambuf {
    int overflow(int c) override { return c; }
  } null_;
  std::streambuf* out_;
  std::streambuf* err_;
};

// OCTOMAP_DEBUG writes with fprintf(stderr) ("reading 1 nodes from binary file...", " done."),
// past QuietOctoMap's stream buffers. File reads and writes that only the CLI performs silence
// file descriptor 2 itself for their duration (process-wide, so never on cairnd's paths).
class QuietStderrFd {
 public:
  QuietStderrFd() {
    std::fflush(stderr);
    saved_ = ::dup(2);
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved_ >= 0 && null >= 0) ::dup2(null, 2);
    if (null >= 0) ::close(null);
  }
  ~QuietStderrFd() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      ::dup2(saved_, 2);
      ::close(saved_);
    }
  }
  QuietStderrFd(const QuietStderrFd&) = delete;
  QuietStderrFd& operator=(const QuietStderrFd&) = delete;

 private:
  int saved_ = -1;
};

}  // namespace cairn::perception::detail_quiet
