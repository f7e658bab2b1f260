// The embedded hostile run of issue "Hostile input": seeded hostile variants of every documented
// request (docs/examples/), each answered by its own `cairn query` process, as a user would run
// them. Every process is watched: its exit status, its wall time, its peak resident memory
// (wait4's ru_maxrss). A crash (signal), a hang (past --timeout) or a process above --max-rss-mb
// fails the run, and its input is kept in --keep for a regression test.
//
//   build/bin/hostile_run --cairn build/bin/cairn --per-example 250 --jobs 2
//
// With --cairnd, the same variants go to one real cairnd over DDS instead (through `cairn query
// --server --lines`, in batches): after every batch cairnd must be alive, its resident memory under
// --max-rss-mb, and a valid path query must still be answered OK.
#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <map>
#include <sstream>
#include <thread>

#include "tools/hostile_variants.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

struct Child {
  pid_t pid = -1;
  size_t index = 0;
  Clock::time_point started;
  bool killed = false;
};

struct Outcome {
  int exit_code = 0;  // -signal for a crash
  bool hung = false;
  double seconds = 0;
  long max_rss_kib = 0;
};


// Runs a command line (no shell), stdout into `out_file`; its exit status, or -signal.
int RunTo(const std::vector<std::string>& args, const std::string& out_file) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int out = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(out, 1), ::dup2(null, 2);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

// The service-level run: every variant through one cairnd, batch by batch.
int RunAgainstCairnd(const std::string& cairn, const std::string& cairnd, std::vector<std::string> variants,
                     const std::string& work, long max_rss_mb, unsigned seed) {
  const std::string domain = std::to_string(150 + ::getpid() % 60);
  const pid_t server = ::fork();
  if (server == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1), ::dup2(null, 2);
    ::execl(cairnd.c_str(), cairnd.c_str(), "--domain", domain.c_str(), "--workers", "2", "--log-level", "error",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const std::string probe = work + "/probe.json";
  std::ofstream(probe) << R"({"type":"path","id":"probe","start":[0,0],"goal":[30.48,30.48],"robot_radius":2.45})";
  const std::vector<std::string> probe_cmd = {cairn, "query", "--server", "--domain", domain, "--timeout-ms", "30000", probe};
  bool ready = false;
  for (int i = 0; i < 60 && !ready; ++i) ready = RunTo(probe_cmd, work + "/probe.out") == 0;
  int batches = 0, replies = 0, expected = 0, probes_ok = 0, failures = 0;
  long peak = 0;
  constexpr size_t kBatch = 100;
  const auto t0 = Clock::now();
  for (size_t start = 0; ready && start < variants.size(); start += kBatch) {
    const std::string batch = work + "/batch.jsonl";
    {
      std::ofstream out(batch, std::ios::binary);
      for (size_t i = start; i < std::min(variants.size(), start + kBatch); ++i) {
        std::string line = variants[i];
        std::replace(line.begin(), line.end(), '\n', ' ');  // one request per line
        if (line.find_first_not_of(" \t\r") != std::string::npos) ++expected;  // blank lines are skipped
        out << line << "\n";
      }
    }
    const int rc = RunTo({cairn, "query", "--server", "--lines", batch, "--domain", domain, "--timeout-ms", "30000"},
                         work + "/batch.out");
    std::ifstream got(work + "/batch.out");
    std::string line;
    while (std::getline(got, line)) ++replies;
    ++batches;
    if (rc < 0 || ::kill(server, 0) != 0) {
      ++failures;
      std::fprintf(stderr, "batch %d: cairn rc %d, cairnd %s\n", batches, rc, ::kill(server, 0) == 0 ? "alive" : "DEAD");
      break;
    }
    peak = std::max(peak, cairn::tools::RssKiB(server));
    if (RunTo(probe_cmd, work + "/probe.out") == 0) ++probes_ok; else ++failures;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const bool alive = ::kill(server, 0) == 0;
  ::kill(server, SIGTERM);
  int status = 0;
  ::waitpid(server, &status, 0);
  const bool over = peak > max_rss_mb * 1024;
  std::printf(
      "{\"mode\": \"cairnd\", \"variants\": %zu, \"seed\": %u, \"batches\": %d, \"reply_lines\": %d, "
      "\"expected_replies\": %d, \"probes_ok\": %d, \"failures\": %d, \"cairnd_alive\": %s, \"cairnd_exit\": %d, \"peak_rss_mb\": %.1f, "
      "\"max_rss_mb\": %ld, \"wall_s\": %.1f}\n",
      variants.size(), seed, batches, replies, expected, probes_ok, failures, alive ? "true" : "false",
      WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status), peak / 1024.0, max_rss_mb, wall);
  return ready && alive && failures == 0 && !over && replies == expected ? 0 : 1;
}

pid_t Spawn(const std::string& cairn, const std::string& file, long limit_mib) {
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  // Child: quiet, bounded address space (a safety net for this machine, not the measurement).
  const int null = ::open("/dev/null", O_WRONLY);
  ::dup2(null, 1), ::dup2(null, 2);
  rlimit as{static_cast<rlim_t>(limit_mib) << 20, static_cast<rlim_t>(limit_mib) << 20};
  ::setrlimit(RLIMIT_AS, &as);
  ::execl(cairn.c_str(), cairn.c_str(), "query", file.c_str(), static_cast<char*>(nullptr));
  ::_exit(127);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Hostile variants of every documented request, each through its own `cairn query`"};
  std::string cairnd;
  std::string cairn = "build/bin/cairn", examples = "docs/examples", work = "out/hostile", keep = "out/hostile/kept";
  int per_example = 250, jobs = 2;
  unsigned seed = 15;
  double timeout_s = 30;
  long max_rss_mb = 2048, limit_mib = 8192;
  app.add_option("--cairn", cairn, "the cairn binary");
  app.add_option("--cairnd", cairnd, "send the variants to this cairnd over DDS instead (one server, batches of 100)");
  app.add_option("--examples", examples, "directory of documented requests (*.json; dds_* skipped)");
  app.add_option("--per-example", per_example, "variants per example")->check(CLI::Range(1, 100000));
  app.add_option("--seed", seed, "generator seed (the same seed, the same variants)");
  app.add_option("--jobs", jobs, "processes at once")->check(CLI::Range(1, 64));
  app.add_option("--timeout", timeout_s, "seconds before a process counts as hung")->check(CLI::Range(1.0, 3600.0));
  app.add_option("--max-rss-mb", max_rss_mb, "peak resident memory a process may reach")->check(CLI::Range(16, 1 << 20));
  app.add_option("--work", work, "directory for the generated variants");
  app.add_option("--keep", keep, "where inputs that crashed, hung or bloated are copied");
  CLI11_PARSE(app, argc, argv);

  std::mt19937 rng(seed);
  std::vector<std::string> files;
  std::map<std::string, int> per_type;
  std::vector<fs::path> sources;
  for (const auto& e : fs::directory_iterator(examples)) {
    if (e.path().extension() != ".json" || e.path().filename().string().rfind("dds_", 0) == 0) continue;
    std::ifstream in(e.path());
    const auto j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_object() && j.contains("type")) sources.push_back(e.path());  // requests, not specs
  }
  std::sort(sources.begin(), sources.end());  // directory order is not stable; the seed must be
  fs::create_directories(work);
  for (const auto& src : sources) {
    std::ifstream in(src);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string stem = src.stem().string();
    int k = 0;
    for (const auto& v : cairn::tools::HostileVariants(ss.str(), rng, per_example, cairn::tools::HostileMix::kAll)) {
      const std::string file = work + "/" + stem + "_" + std::to_string(k++) + ".json";
      std::ofstream(file, std::ios::binary) << v;
      files.push_back(file);
    }
    per_type[stem] = k;
  }
  std::shuffle(files.begin(), files.end(), rng);
  if (!cairnd.empty()) {
    std::vector<std::string> texts;
    for (const auto& f : files) {
      std::ifstream in(f, std::ios::binary);
      std::stringstream ss;
      ss << in.rdbuf();
      texts.push_back(ss.str());
    }
    return RunAgainstCairnd(cairn, cairnd, std::move(texts), work, max_rss_mb, seed);
  }

  std::vector<Outcome> outcomes(files.size());
  std::vector<Child> running;
  size_t next = 0, done = 0;
  const auto t0 = Clock::now();
  while (done < files.size()) {
    while (next < files.size() && static_cast<int>(running.size()) < jobs) {
      running.push_back({Spawn(cairn, files[next], limit_mib), next, Clock::now(), false});
      ++next;
    }
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      rusage ru{};
      const pid_t r = ::wait4(it->pid, &status, WNOHANG, &ru);
      const double s = std::chrono::duration<double>(Clock::now() - it->started).count();
      if (r == 0) {
        if (s > timeout_s && !it->killed) {
          ::kill(it->pid, SIGKILL);
          it->killed = true;
        }
        ++it;
        continue;
      }
      Outcome& o = outcomes[it->index];
      o.seconds = s;
      o.max_rss_kib = ru.ru_maxrss;
      o.hung = it->killed;
      o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
      ++done;
      it = running.erase(it);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();

  int ok = 0, status_error = 0, refused = 0, crashes = 0, hangs = 0, bloated = 0, other = 0;
  long peak = 0;
  double slowest = 0;
  std::string slowest_file, peak_file;
  fs::create_directories(keep);
  for (size_t i = 0; i < files.size(); ++i) {
    const Outcome& o = outcomes[i];
    bool bad = false;
    if (o.hung) {
      ++hangs, bad = true;
    } else if (o.exit_code < 0) {
      ++crashes, bad = true;
    } else if (o.exit_code == 0) {
      ++ok;
    } else if (o.exit_code == 3) {
      ++status_error;  // a reply with a status other than OK
    } else if (o.exit_code == 1) {
      ++refused;  // refused before a reply (unparseable JSON, unknown type)
    } else {
      ++other, bad = true;
    }
    if (o.max_rss_kib > max_rss_mb * 1024) ++bloated, bad = true;
    if (o.max_rss_kib > peak) peak = o.max_rss_kib, peak_file = files[i];
    if (o.seconds > slowest) slowest = o.seconds, slowest_file = files[i];
    if (bad) fs::copy_file(files[i], keep + "/" + fs::path(files[i]).filename().string(), fs::copy_options::overwrite_existing);
  }
  std::printf(
      "{\"variants\": %zu, \"examples\": %zu, \"seed\": %u, \"ok\": %d, \"status_not_ok\": %d, "
      "\"refused_before_reply\": %d, \"crashes\": %d, \"hangs\": %d, \"over_memory_bound\": %d, \"other_exit\": %d, "
      "\"peak_rss_mb\": %.1f, \"peak_rss_input\": \"%s\", \"slowest_s\": %.2f, \"slowest_input\": \"%s\", "
      "\"timeout_s\": %.0f, \"max_rss_mb\": %ld, \"wall_s\": %.1f}\n",
      files.size(), sources.size(), seed, ok, status_error, refused, crashes, hangs, bloated, other, peak / 1024.0,
      peak_file.c_str(), slowest, slowest_file.c_str(), timeout_s, max_rss_mb, wall);
  return crashes + hangs + bloated + other == 0 ? 0 : 1;
}
