// Every JSON document and file set a command reads besides queries and maps (issue "Hostile
// input, second round"): region tables, DDS configs, tiles indexes, bench-planners specs and
// DDS Security folders. The first byte picks the document; the rest is it (for a security
// folder: its six files, separated by lines "--8<--"). A finding is a crash, a sanitizer report,
// an escaping exception, or a document accepted with values outside its documented ranges.
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "bench_spec.h"
#include "cairn/services/dds_config.h"
#include "cairn/services/dds_security.h"
#include "cairn/services/regions.h"
#include "fuzz/fuzz_support.h"
#include "tile_index.h"

namespace {

void Require(bool holds) {
  if (!holds) std::abort();  // accepted outside the documented range: a finding
}

void SecurityFolder(const std::string& text) {
  const char* dir = std::getenv("TMPDIR");
  const std::string folder = std::string(dir && *dir ? dir : "/tmp") + "/cairn_fuzz_sec_" + std::to_string(::getpid());
  std::filesystem::create_directories(folder);
  const auto files = cairn::services::SecurityFilesIn(folder);
  const std::string* paths[] = {&files.identity_ca, &files.permissions_ca, &files.governance,
                                &files.certificate, &files.private_key,     &files.permissions};
  size_t at = 0;
  for (const std::string* path : paths) {
    const size_t end = text.find("\n--8<--\n", at);
    const std::string part = text.substr(at, end == std::string::npos ? std::string::npos : end - at);
    cairn::fuzz::WriteText(*path, part);
    at = end == std::string::npos ? text.size() : end + 8;
  }
  (void)cairn::services::CheckSecurityFiles(files);  // must never prompt, block or crash
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  switch (data[0] % 5) {
    case 0:
      if (auto table = cairn::services::RegionTable::FromJson(text)) {
        Require(table->resolution() > 0.001 && table->resolution() < 100);
        Require(!table->regions().empty());
      }
      break;
    case 1: {
      const std::string path = cairn::fuzz::ScratchFile(data + 1, size - 1, ".json");
      if (auto config = cairn::services::LoadDdsConfig(path)) Require(cairn::services::CheckDdsPorts(*config).ok());
      ::unlink(path.c_str());
      break;
    }
    case 2:
      if (auto index = cairn::app::ParseTileIndex(text)) {
        Require(index->resolution > 0.001 && index->resolution < 100);
        for (const auto& f : index->files) Require(!f.empty() && f[0] != '/');
      }
      break;
    case 3: {
      const char* dir = std::getenv("TMPDIR");
      if (auto spec = cairn::app::ParseBenchSpec(text, dir && *dir ? dir : "/tmp")) {
        Require(!spec->problems.empty() && spec->problems.size() <= cairn::app::kMaxBenchProblems);
        Require(!spec->planners.empty() && spec->planners.size() <= cairn::app::kMaxBenchPlanners);
        Require(spec->runs >= 1 && spec->runs <= 1000 && spec->seed > 0);
        for (const auto& p : spec->problems) Require(p.arm || (p.robot_radius > 0 && p.robot_radius <= 1e4));
      }
      break;
    }
    default:
      SecurityFolder(text);
      break;
  }
  return 0;
}
