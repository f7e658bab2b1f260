// `cairn`: the command users type. It builds maps in one process itself (`cairn build-map`) and
// hands every other command to cairn-tools beside it, as git hands `git foo` to git-foo (also a
// build that needs PCL's filters or MPI). A build from ROS bags goes to cairn-bags, this file
// built with ROS's libraries (CAIRN_FRONT_READS_BAGS).
//
// Why two programs: cairn-tools links Fast DDS, PCL, OMPL, FCL, GiNaC and cairo, whose loading
// alone costs 0.1 s and 44 MB of resident pages (Debian builds them with BIND_NOW, so every
// relocation is resolved at start). An offline map build is a batch job measured as a whole
// process against OctoMap's graph2tree; it needs OctoMap and the sensor log only.
#include <malloc.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

#include "build_map.h"
#include "report.h"

namespace {

// See BigEnoughForHugePages.
constexpr double kHugePagesFromBytesPerCm2 = 5e3;

// The directory of this executable (cairn-tools is installed beside it).
std::string OwnDirectory() {
  char buffer[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buffer, sizeof buffer - 1);
  if (n <= 0) return ".";
  std::string path(buffer, static_cast<size_t>(n));
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

int RunTools(char** argv, const char* program = "cairn-tools") {
  const std::string tools = OwnDirectory() + "/" + program;
  ::execv(tools.c_str(), argv);  // argv[0] stays: usage lines still say `cairn`
  std::cerr << "cairn: cannot run " << tools << ": " << std::strerror(errno) << "\n";
  return 127;
}

// A map build allocates and frees millions of OctoMap nodes (16 and 64 bytes, one new each), and
// every page it touches first is a page fault: 10 us apiece in this VM (a 2 MiB transparent huge
// page costs about as much as two 4 KiB ones). glibc's malloc grows its heap in 4 KiB pages; its
// tunable glibc.malloc.hugetlb=1 asks for huge pages but is read only at start (the front used to
// set it and run itself again: a second program start). Done here instead: one arena, no mmap'd
// chunks, no trimming, the heap extended once by a reservation (virtual; pages are made only when
// touched) and that range advised MADV_HUGEPAGE. scan.dat at 5 cm: 350 page faults instead of
// 2,700 (with the tunable) or 33,000 (without), the same peak memory. Not for the smallest builds,
// whose whole heap is a few MiB: rounded up to huge pages it would outgrow graph2tree's.
void UseHugePagesInMalloc() {
  mallopt(M_ARENA_MAX, 1);  // the casting threads allocate little; their arenas would not be advised
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, INT32_MAX);
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  // A quarter of memory, at most 1 GiB (asked for more, brk was refused here and malloc fell back
  // to mmap): a build that outgrows it goes on in 4 KiB pages.
  const size_t reserve = std::min<size_t>(size_t{1} << 30, pages > 0 && page > 0 ? size_t(pages) * size_t(page) / 4 : 0);
  if (reserve == 0) return;
  char* const start = static_cast<char*>(sbrk(0));
  void* block = malloc(reserve);
  if (!block) return;
  free(block);  // back to the heap's top, kept (no trimming)
  char* const end = static_cast<char*>(sbrk(0));
  const uintptr_t huge = uintptr_t{2} << 20;
  char* const first = reinterpret_cast<char*>((reinterpret_cast<uintptr_t>(start) + huge - 1) & ~(huge - 1));
  if (end > first) madvise(first, static_cast<size_t>(end - first), MADV_HUGEPAGE);  // advisory
}

// The inputs' bytes over the voxel's face in cm² stand in for the heap a build will touch (a scan's
// voxels grow with its area): spherical_scan.graph (0.29 MB, 10,201 points) gives 2,900 at 10 cm
// (plain pages: its heap is ~2 MiB) and 11,400 at 5 cm (huge pages: 15 -> 9 ms of building);
// scan.dat's ScanGraph (2.5 MB, 88,206 points) 24,700 at 10 cm.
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
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    for (int i = 1; i < argc; ++i) cairn::app::JsonOutput() = cairn::app::JsonOutput() || std::string(argv[i]) == "--json";
    return cairn::app::ReportFailure(std::string(e.what()) + " (--help lists the options)", 1);  // as cairn-tools
  }
  if (build_map.mpi || cairn::app::NeedsCloudFilter(build_map)) return RunTools(argv);  // MPI, PCL
#ifdef CAIRN_FRONT_READS_BAGS
  cairn::app::SetBagBuild(cairn::app::BuildFromBags);
#else
  // ROS bags: cairn-bags is this front built with ROS's libraries, which want the shared
  // libstdc++ (this one links it statically); cairn-tools would cost 44 MB more of peak memory.
  if (cairn::app::HasBagInputs(build_map)) return RunTools(argv, "cairn-bags");
#endif
  if (BigEnoughForHugePages(build_map)) UseHugePagesInMalloc();
  cairn::app::ApplyMemoryCeiling();
  try {
    return cairn::app::RunBuildMap(build_map);
  } catch (const std::bad_alloc&) {
    return cairn::app::ReportFailure(cairn::app::OutOfMemoryMessage(), 1);
  }
}
