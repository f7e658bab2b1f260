#pragma once
// Shared by the bag tests: a file's bytes, and `cairn ARGS` run as a user runs it (the front hands
// bag builds to cairn-bags beside it), its exit code and both outputs.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "common/files.h"

namespace cairn::bags::testing {

inline std::string Slurp(const std::string& path) { return cairn::testing::ReadFileBytes(path); }

struct CliRun {
  int code;
  std::string out, err;
};

/// `cairn ARGS`, its outputs kept in `dir`/cli.out and cli.err.
inline CliRun Cairn(const std::string& dir, const std::string& args) {
  const std::string out = dir + "/cli.out", err = dir + "/cli.err";
  const int status = std::system((std::string(CAIRN_PATH) + " " + args + " > " + out + " 2> " + err).c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), Slurp(out), Slurp(err)};
}

/// A suite whose bags are written once, by their real writers, into a folder of its own that the
/// suite removes: `Suite::kFolder` names it, `Suite::WriteCommand(dir)` is the shell command that
/// writes them (its output goes to `dir`/writers.log, shown when it failed).
template <typename Suite>
class WrittenBags : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(::testing::TempDir() + "/" + Suite::kFolder + "_" + std::to_string(getpid()));
    std::filesystem::create_directories(*dir_);
    const std::string cmd = "( " + Suite::WriteCommand(*dir_) + " ) > " + *dir_ + "/writers.log 2>&1";
    written_ = std::system(cmd.c_str()) == 0;
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
  }
  void SetUp() override { ASSERT_TRUE(written_) << "the test bags could not be written:\n" << Slurp(Path("writers.log")); }

  static std::string Path(const std::string& name) { return *dir_ + "/" + name; }
  static CliRun Cairn(const std::string& args) { return testing::Cairn(*dir_, args); }

  static inline std::string* dir_ = nullptr;
  static inline bool written_ = false;
};

}  // namespace cairn::bags::testing
