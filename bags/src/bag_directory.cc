#include "bag_directory.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>

namespace cairn::bags::detail {

namespace fs = std::filesystem;

bool IsBagDirectory(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec) && fs::is_regular_file(fs::path(path) / "metadata.yaml", ec);
}

Result<std::vector<std::string>> BagDirectoryFiles(const std::string& dir) {
  const std::string metadata = (fs::path(dir) / "metadata.yaml").string();
  std::error_code ec;
  const auto size = fs::file_size(metadata, ec);
  if (ec || size > (1u << 20)) return Error{metadata + ": missing, or larger than 1 MiB"};
  try {
    const YAML::Node root = YAML::LoadFile(metadata);
    const YAML::Node info = root["rosbag2_bagfile_information"];
    if (!info || !info.IsMap()) return Error{metadata + ": no rosbag2_bagfile_information map"};
    const std::string storage = info["storage_identifier"] ? info["storage_identifier"].as<std::string>() : "";
    if (storage != "sqlite3" && storage != "mcap")
      return Error{metadata + ": storage_identifier '" + storage + "' (sqlite3 and mcap are read)"};
    const std::string compression = info["compression_format"] ? info["compression_format"].as<std::string>() : "";
    if (!compression.empty())
      return Error{metadata + ": its files are compressed whole (" + compression + ", compression_mode " +
                   (info["compression_mode"] ? info["compression_mode"].as<std::string>() : std::string("?")) +
                   "); `ros2 bag decompress` them first"};
    const YAML::Node files = info["relative_file_paths"];
    if (!files || !files.IsSequence() || files.size() == 0)
      return Error{metadata + ": relative_file_paths names no file"};
    std::vector<std::string> out;
    for (const auto& f : files) {
      const fs::path name = f.as<std::string>();
      if (name.is_absolute() || name.lexically_normal().string().rfind("..", 0) == 0)
        return Error{metadata + ": '" + name.string() + "' lies outside the bag directory"};
      const std::string path = (fs::path(dir) / name).string();
      if (!fs::is_regular_file(path, ec)) return Error{metadata + " names " + name.string() + ", which is missing"};
      out.push_back(path);
    }
    return out;
  } catch (const YAML::Exception& e) {
    return Error{metadata + ": not readable YAML: " + e.what()};
  }
}

}  // namespace cairn::bags::detail
