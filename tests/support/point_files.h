// Test support: point clouds read back as an outside reader would, from their headers: a
// binary little-endian PLY (CloudCompare's `scalar_*` fields) or a binary PCD v0.7
// (PCL). Each point's values by field name, as doubles; the header's fields in order.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/support/files.h"

namespace fslab::testing {

struct PointFile {
  std::string header;               // up to and including the line that ends it
  std::vector<std::string> fields;  // in the file's order
  std::vector<std::map<std::string, double>> points;
};

namespace point_files_detail {

// The binary records after the header: field i is a float (sizes[i] 4) or a double (8).
inline void readRecords(const std::string& data, std::size_t start, std::size_t count, PointFile* f,
                        const std::vector<int>& sizes) {
  std::size_t record = 0;
  for (int s : sizes) record += s;
  if (data.size() != start + count * record) throw std::runtime_error("point file: wrong data size");
  const char* p = data.data() + start;
  for (std::size_t n = 0; n < count; ++n) {
    std::map<std::string, double> point;
    for (std::size_t i = 0; i < f->fields.size(); ++i) {
      if (sizes[i] == 4) {
        float v;
        std::memcpy(&v, p, 4);
        point[f->fields[i]] = v;
      } else {
        double v;
        std::memcpy(&v, p, 8);
        point[f->fields[i]] = v;
      }
      p += sizes[i];
    }
    f->points.push_back(point);
  }
}

// Sets f->header to data's first `length` bytes and returns its lines.
inline std::vector<std::string> headerLines(const std::string& data, std::size_t length, PointFile* f) {
  f->header = data.substr(0, length);
  std::vector<std::string> lines;
  std::istringstream in(f->header);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

}  // namespace point_files_detail

inline PointFile readPly(const std::filesystem::path& path) {
  const std::string data = slurp(path);
  const std::size_t end = data.find("end_header\n");
  if (data.rfind("ply\nformat binary_little_endian 1.0\n", 0) != 0 || end == std::string::npos)
    throw std::runtime_error(path.string() + ": not a binary little-endian PLY");
  PointFile f;
  std::size_t count = 0;
  std::vector<int> sizes;
  for (const std::string& line : point_files_detail::headerLines(data, end + 11, &f)) {
    std::istringstream words(line);
    std::string key, a, b;
    words >> key >> a >> b;
    if (key == "element" && a == "vertex") count = std::stoul(b);
    if (key == "property") {
      if (a != "float" && a != "double") throw std::runtime_error("PLY: unexpected type " + a);
      f.fields.push_back(b);
      sizes.push_back(a == "float" ? 4 : 8);
    }
  }
  point_files_detail::readRecords(data, end + 11, count, &f, sizes);
  return f;
}

inline PointFile readPcd(const std::filesystem::path& path) {
  const std::string data = slurp(path);
  const std::size_t end = data.find("DATA binary\n");
  if (end == std::string::npos) throw std::runtime_error(path.string() + ": not a binary PCD");
  PointFile f;
  std::size_t count = 0;
  std::vector<int> sizes;
  std::vector<std::string> types;
  for (const std::string& line : point_files_detail::headerLines(data, end + 12, &f)) {
    std::istringstream words(line);
    std::string key, w;
    words >> key;
    if (key == "FIELDS")
      while (words >> w) f.fields.push_back(w);
    if (key == "SIZE")
      while (words >> w) sizes.push_back(std::stoi(w));
    if (key == "TYPE")
      while (words >> w) types.push_back(w);
    if (key == "POINTS") words >> count;
  }
  if (sizes.size() != f.fields.size() || types.size() != f.fields.size())
    throw std::runtime_error("PCD: FIELDS, SIZE and TYPE differ in length");
  for (const std::string& t : types)
    if (t != "F") throw std::runtime_error("PCD: unexpected TYPE " + t);
  point_files_detail::readRecords(data, end + 12, count, &f, sizes);
  return f;
}

}  // namespace fslab::testing
