#pragma once
// Shared by the bag tests: a file's bytes, and `cairn ARGS` run as a user runs it (the front hands
// bag builds to cairn-bags beside it), its exit code and both outputs.
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace cairn::bags::testing {

inline std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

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

}  // namespace cairn::bags::testing
