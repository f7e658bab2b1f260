// `cairn`: the command users type. It builds maps in one process itself (`cairn build-map`) and
// hands every other command to cairn-tools beside it, as git hands `git foo` to git-foo (also a
// build that needs PCL's filters or MPI).
//
// Why two programs: cairn-tools links Fast DDS, PCL, OMPL, FCL, GiNaC and cairo, whose loading
// alone costs 0.1 s and 44 MB of resident pages (Debian builds them with BIND_NOW, so every
// relocation is resolved at start). An offline map build is a batch job measured as a whole
// process against OctoMap's graph2tree; it needs OctoMap and the sensor log only.
#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

#include "build_map.h"
#include "report.h"

namespace {

// See BigEnoughForHugePages.
constexpr double kHugePagesFromBytesPerCm2 = 2e4;

// The directory of this executable (cairn-tools is installed beside it).
std::string OwnDirectory() {
  char buffer[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buffer, sizeof buffer - 1);
  if (n <= 0) return ".";
  std::string path(buffer, static_cast<size_t>(n));
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

int RunTools(char** argv) {
  const std::string tools = OwnDirectory() + "/cairn-tools";
  ::execv(tools.c_str(), argv);  // argv[0] stays: usage lines still say `cairn`
  std::cerr << "cairn: cannot run " << tools << ": " << std::strerror(errno) << "\n";
  return 127;
}

// A map build allocates and frees millions of OctoMap nodes (16 and 64 bytes, one new each), and
// glibc's malloc grows its heap in 4 KiB pages: a fault per page, a TLB entry per page. glibc's
// tunable glibc.malloc.hugetlb=1 (glibc 2.35+) has malloc ask for transparent huge pages instead
// (Debian's THP mode is "madvise"): scan.dat at 5 cm in 1.10 s instead of 1.58 s, the same
// memory. Tunables are read once at start, so the front sets it and runs itself again; if that
// fails it carries on without.
void UseHugePagesInMalloc(char** argv) {
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables && std::strstr(tunables, "glibc.malloc.hugetlb")) return;
  const std::string value = (tunables && *tunables ? std::string(tunables) + ":" : "") + "glibc.malloc.hugetlb=1";
  if (::setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  ::execv("/proc/self/exe", argv);
}

// Running itself again costs a second program start (loading and relocating its libraries, a
// few milliseconds), which is most of a small build: huge pages are worth it only when the tree
// will have millions of nodes. The inputs' bytes over the voxel's face in cm² stand in for that
// (a scan's voxels grow with its area): spherical_scan.graph (0.29 MB, 10,201 points) gives 2,900
// at 10 cm and 11,400 at 5 cm, where huge pages gained nothing measurable; scan.dat's ScanGraph
// (2.5 MB, 88,206 points) 24,700 at 10 cm, where they took a quarter off the CPU time.
bool BigEnoughForHugePages(const cairn::app::BuildMapArgs& a) {
  double bytes = 0;
  for (const auto& input : a.inputs) {
    struct stat st {};
    if (::stat(input.c_str(), &st) == 0 && S_ISREG(st.st_mode)) bytes += static_cast<double>(st.st_size);
  }
  const double per_cm2 = bytes / (a.resolution * a.resolution * 1e4);
  return per_cm2 > kHugePagesFromBytesPerCm2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) != "build-map") return RunTools(argv);
  CLI::App app{"cairn: world-model and geometry queries for field robots"};
  app.option_defaults()->always_capture_default();
  cairn::app::BuildMapArgs build_map;
  auto* bm = cairn::app::AddBuildMapCommand(app, &build_map);
  bm->add_flag("--json", cairn::app::JsonOutput(), "print one JSON summary on stdout instead of text lines");
  CLI11_PARSE(app, argc, argv);
  if (build_map.mpi || cairn::app::NeedsCloudFilter(build_map)) return RunTools(argv);  // MPI, PCL
  if (BigEnoughForHugePages(build_map)) UseHugePagesInMalloc(argv);
  return cairn::app::RunBuildMap(build_map);
}
