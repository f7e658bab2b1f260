// Every reader of a file a user names (Hostile input, items 3 and 5): the Cairn sensor log,
// point clouds (.pcd, .ply, .xyz), OctoMap trees (.bt, .ot) and ScanGraphs (.graph). The first
// byte picks the format; the rest is the file.
#include "cairn/perception/bounded_file.h"
#include "cairn/perception/point_cloud_io.h"
#include "cairn/perception/world_model.h"
#include "cairn/services/sensor_log.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* kSuffix[] = {".cairnlog", ".pcd", ".ply", ".xyz", ".bt", ".ot", ".graph"};
  const int kind = data[0] % 7;
  const std::string path = cairn::fuzz::ScratchFile(data + 1, size - 1, kSuffix[kind]);
  switch (kind) {
    case 0:
      (void)cairn::services::ReadSensorLog(path);
      break;
    case 1:
    case 2:
    case 3:
      (void)cairn::perception::ReadPointCloud(path);
      break;
    case 4:
    case 5:
      if (auto map = cairn::perception::WorldModel::Read(path)) (void)map->Stats();
      break;
    default: {
      cairn::perception::WorldModel model(0.5);
      (void)model.InsertScanGraph(path, 20.0, false, nullptr);
      break;
    }
  }
  ::unlink(path.c_str());
  return 0;
}
