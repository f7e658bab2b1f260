#include "cairn/perception/point_cloud_io.h"

#include "cairn/perception/bounded_file.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <filesystem>
#include <sstream>

namespace cairn::perception {
namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

constexpr size_t kMaxExpansion = 100, kMinDecompressBudget = size_t{64} << 20;

Result<std::string> Slurp(const std::string& path) {
  if (EndsWith(path, ".bz2")) {
    // Quote for the shell; paths with single quotes are refused.
    CAIRN_RETURN_IF_ERROR(CheckRegularFile(path, kMaxInputFileBytes));
    if (path.find('\'') != std::string::npos) {
      return Error{"path contains a quote: " + path};
    }
    std::unique_ptr<FILE, int (*)(FILE*)> p(popen(("bzcat -- '" + path + "' 2>/dev/null").c_str(), "r"), pclose);
    if (!p) {
      return Error{"cannot run bzcat on " + path};
    }
    // A budget on the expansion as well as the size: text clouds compress 3-10x (scan.dat 2.9x),
    // while a 332 KB bomb expanding to 1 GiB took 2.1 GB and 40 s before any parsing error.
    std::error_code ec;
    const size_t compressed = static_cast<size_t>(std::filesystem::file_size(path, ec));
    const size_t limit = std::min(kMaxInputFileBytes, std::max(kMinDecompressBudget, kMaxExpansion * compressed));
    std::string out;
    char buf[1 << 16];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, p.get())) > 0) {
      out.append(buf, n);
      if (out.size() > limit) {
        return Error{path + " (" + std::to_string(compressed) + " bytes) decompresses to more than " +
                     std::to_string(limit) + " bytes: at most " + std::to_string(kMaxExpansion) +
                     " times its size (or 64 MiB) is read"};
      }
    }
    if (out.empty()) {
      return Error{"cannot decompress " + path};
    }
    return out;
  }
  return ReadRegularFile(path, kMaxInputFileBytes);
}

// Whether `count` records of `stride` bytes fit in data after `offset`, without the overflow of
// offset + count * stride that a crafted header count (2^63) would cause.
bool RecordsFit(const std::string& data, size_t offset, size_t count, size_t stride) {
  if (offset > data.size() || stride == 0) return false;
  return count <= (data.size() - offset) / stride;
}

Result<std::vector<Eigen::Vector3d>> ParseText(const std::string& text) {
  std::vector<Eigen::Vector3d> out;
  std::istringstream in(text);
  std::string line;
  size_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    double x, y, z;
    if (!(ls >> x >> y >> z) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
      return Error{"line " + std::to_string(n) + " is not three finite numbers: '" + line.substr(0, 80) + "'"};
    }
    out.emplace_back(x, y, z);
  }
  return out;
}

// The first three numbers of each of up to `count` lines (PCD and PLY ascii bodies).
// A body with fewer lines than its header declares is truncated, an error (a PLY declaring 1000
// vertices with 3 used to build 3 points and exit 0).
Status ReadAsciiPoints(std::istream& in, size_t count, const char* what, std::vector<Eigen::Vector3d>* out) {
  std::string line;
  size_t i = 0;
  for (; i < count && std::getline(in, line); ++i) {
    std::istringstream ls(line);
    double x, y, z;
    if (!(ls >> x >> y >> z)) return Error{std::string(what) + " " + std::to_string(i) + " is malformed"};
    out->emplace_back(x, y, z);
  }
  if (i < count)
    return Error{std::string(what) + "s: the header declares " + std::to_string(count) + ", the file holds " +
                 std::to_string(i) + " (truncated)"};
  return Status();
}

// Reads a text header line by line, each split into its first word and the rest, until
// `line(key, rest)` returns false (the header's last line); returns the offset just past it.
template <typename F>
size_t ReadHeader(std::istream& in, F line) {
  size_t end = 0;
  for (std::string text; std::getline(in, text);) {
    end = static_cast<size_t>(in.tellg());
    std::istringstream rest(text);
    std::string key;
    rest >> key;
    if (!line(key, rest)) break;
  }
  return end;
}

Result<std::vector<Eigen::Vector3d>> ParsePcd(const std::string& data) {
  std::istringstream in(data);
  std::string format;
  size_t points = 0;
  std::vector<std::string> fields, types;
  std::vector<int> sizes;
  const size_t header_end = ReadHeader(in, [&](const std::string& key, std::istringstream& ls) {
    if (key == "FIELDS") for (std::string f; ls >> f;) fields.push_back(f);
    else if (key == "SIZE") for (int s; ls >> s;) sizes.push_back(s);
    else if (key == "TYPE") for (std::string t; ls >> t;) types.push_back(t);
    else if (key == "POINTS") ls >> points;
    else if (key == "DATA") ls >> format;
    return key != "DATA";
  });
  if (fields.size() < 3 || fields[0] != "x" || fields[1] != "y" || fields[2] != "z" || sizes.size() != fields.size()) {
    return Error{"PCD needs FIELDS x y z ... with matching SIZE"};
  }
  std::vector<Eigen::Vector3d> out;
  if (format == "ascii") {
    CAIRN_RETURN_IF_ERROR(ReadAsciiPoints(in, points, "PCD point", &out));
  } else if (format == "binary") {
    size_t stride = 0;
    for (size_t k = 0; k < sizes.size(); ++k) {
      if (sizes[k] < 1 || sizes[k] > 8 || (k < 3 && sizes[k] != 4 && sizes[k] != 8)) {
        return Error{"PCD SIZE of field " + fields[k] + " must be 1..8 bytes (x, y, z: 4 or 8), got " + std::to_string(sizes[k])};
      }
      stride += static_cast<size_t>(sizes[k]);
    }
    if (!RecordsFit(data, header_end, points, stride)) {
      return Error{"PCD is truncated: " + std::to_string(points) + " points announced"};
    }
    const char* p = data.data() + header_end;
    for (size_t i = 0; i < points; ++i, p += stride) {
      double v[3];
      size_t off = 0;
      for (int k = 0; k < 3; ++k) {
        if (sizes[k] == 4) {
          float f;
          std::memcpy(&f, p + off, 4);
          v[k] = f;
        } else {
          std::memcpy(&v[k], p + off, 8);
        }
        off += sizes[k];
      }
      out.emplace_back(v[0], v[1], v[2]);
    }
  } else {
    return Error{"PCD DATA " + format + " is not supported (ascii, binary)"};
  }
  if (out.size() != points) {
    return Error{"PCD has " + std::to_string(out.size()) + " of " + std::to_string(points) + " points"};
  }
  return out;
}

Result<std::vector<Eigen::Vector3d>> ParsePly(const std::string& data) {
  std::istringstream in(data);
  std::string format;
  size_t vertices = 0;
  std::vector<std::pair<std::string, std::string>> props;  // type, name of vertex properties
  bool in_vertex = false;
  const size_t header_end = ReadHeader(in, [&](const std::string& key, std::istringstream& ls) {
    if (key == "format") {
      ls >> format;
    } else if (key == "element") {
      std::string name;
      ls >> name;
      in_vertex = name == "vertex";
      if (in_vertex) ls >> vertices;
    } else if (key == "property" && in_vertex) {
      std::string type, name;
      ls >> type >> name;
      props.push_back({type, name});
    }
    return key != "end_header";
  });
  if (props.size() < 3 || props[0].second != "x" || props[1].second != "y" || props[2].second != "z") {
    return Error{"PLY vertices need properties x y z first"};
  }
  auto size_of = [](const std::string& t) {
    if (t == "double" || t == "float64") return 8;
    if (t == "float" || t == "float32" || t == "int" || t == "uint" || t == "int32" || t == "uint32") return 4;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    return 1;
  };
  std::vector<Eigen::Vector3d> out;
  if (format == "ascii") {
    CAIRN_RETURN_IF_ERROR(ReadAsciiPoints(in, vertices, "PLY vertex", &out));
  } else if (format == "binary_little_endian") {
    size_t stride = 0;
    for (const auto& p : props) stride += size_of(p.first);
    for (int k = 0; k < 3; ++k)
      if (size_of(props[k].first) != 4 && size_of(props[k].first) != 8) {
        return Error{"PLY x, y, z must be float or double"};
      }
    if (!RecordsFit(data, header_end, vertices, stride)) {
      return Error{"PLY is truncated"};
    }
    const char* p = data.data() + header_end;
    for (size_t i = 0; i < vertices; ++i, p += stride) {
      double v[3];
      size_t off = 0;
      for (int k = 0; k < 3; ++k) {
        if (size_of(props[k].first) == 8) {
          std::memcpy(&v[k], p + off, 8);
        } else {
          float f;
          std::memcpy(&f, p + off, 4);
          v[k] = f;
        }
        off += size_of(props[k].first);
      }
      out.emplace_back(v[0], v[1], v[2]);
    }
  } else {
    return Error{"PLY format " + format + " is not supported"};
  }
  return out;
}

}  // namespace

Result<std::vector<Eigen::Vector3d>> ReadPointCloud(const std::string& path) {
  auto data = Slurp(path);
  if (!data) return data.error();
  const std::string base = EndsWith(path, ".bz2") ? path.substr(0, path.size() - 4) : path;
  if (EndsWith(base, ".pcd")) return ParsePcd(*data);
  if (EndsWith(base, ".ply")) return ParsePly(*data);
  return ParseText(*data);
}

Status WritePcd(const std::vector<Eigen::Vector3d>& pts, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) {
    return Error{"cannot write " + path};
  }
  out << "# .PCD v0.7 - Point Cloud Data file format (written by Cairn)\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n"
      << "TYPE F F F\nCOUNT 1 1 1\nWIDTH " << pts.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS "
      << pts.size() << "\nDATA binary\n";
  for (const auto& p : pts) {
    const float v[3] = {float(p.x()), float(p.y()), float(p.z())};
    out.write(reinterpret_cast<const char*>(v), sizeof v);
  }
  if (!out) return Error{"cannot write " + path};
  return Status();
}

Status WritePly(const std::vector<Eigen::Vector3d>& pts, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) {
    return Error{"cannot write " + path};
  }
  out << "ply\nformat binary_little_endian 1.0\ncomment written by Cairn\nelement vertex " << pts.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  for (const auto& p : pts) {
    const float v[3] = {float(p.x()), float(p.y()), float(p.z())};
    out.write(reinterpret_cast<const char*>(v), sizeof v);
  }
  if (!out) return Error{"cannot write " + path};
  return Status();
}

}  // namespace cairn::perception
