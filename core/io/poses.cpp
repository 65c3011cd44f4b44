#include "core/io/poses.h"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/limits.h"

namespace fslab {
namespace {

constexpr const char* kHeader = "index,px,py,pz,qw,qx,qy,qz";
constexpr const char* kColumns[] = {"index", "px", "py", "pz", "qw", "qx", "qy", "qz"};

std::vector<std::string> fieldsOf(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',') out.emplace_back();
    else if (c != '\r') out.back().push_back(c);
  }
  return out;
}

double number(const std::string& s, const std::string& where, const char* column) {
  double v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size())
    throw InputError(where + ": " + column + ": not a number: '" + s + "'");
  if (!std::isfinite(v)) throw InputError(where + ": " + column + ": not finite: '" + s + "'");
  return v;
}

}  // namespace

PoseTrack readPoses(const std::filesystem::path& path) {
  limits::checkFileSize(path, limits::kMaxCsvFileBytes);
  const std::string text = readFile(path);
  PoseTrack poses;
  std::map<long, std::size_t> line_of;
  std::size_t line_no = 0, start = 0;
  bool header = false;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    start = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string where = path.string() + ": line " + std::to_string(line_no);
    if (!header) {
      if (line != kHeader) throw InputError(where + ": expected header '" + kHeader + "', got '" + line + "'");
      header = true;
      continue;
    }
    if (line.empty()) continue;
    const std::vector<std::string> f = fieldsOf(line);
    if (f.size() != 8) throw InputError(where + ": expected 8 fields, got " + std::to_string(f.size()));
    long index = 0;
    const auto [ptr, ec] = std::from_chars(f[0].data(), f[0].data() + f[0].size(), index);
    if (f[0].empty() || ec != std::errc() || ptr != f[0].data() + f[0].size())
      throw InputError(where + ": index: not an integer: '" + f[0] + "'");
    if (index < 0 || index > limits::kMaxFrameIndex)
      throw InputError(where + ": index: " + f[0] + " is not in 0.." + std::to_string(limits::kMaxFrameIndex));
    if (const auto it = line_of.find(index); it != line_of.end())
      throw InputError(where + ": index: " + f[0] + " appears twice (also line " + std::to_string(it->second) + ")");
    double v[8];
    for (int k = 1; k < 8; ++k) v[k] = number(f[k], where, kColumns[k]);
    Eigen::Quaterniond q(v[4], v[5], v[6], v[7]);
    const double norm = q.norm();
    if (!(std::abs(norm - 1.0) <= kPoseQuaternionTolerance)) {
      char buf[96];
      std::snprintf(buf, sizeof buf, ": the quaternion's norm is %.6g, not 1 (within %g)", norm,
                    kPoseQuaternionTolerance);
      throw InputError(where + buf);
    }
    q.normalize();
    poses[index] = Pose{Eigen::Vector3d(v[1], v[2], v[3]), q};
    line_of[index] = line_no;
  }
  if (!header) throw InputError(path.string() + ": empty (no header '" + kHeader + "')");
  return poses;
}

std::string posesCsv(const PoseTrack& poses) {
  std::string out = std::string(kHeader) + "\n";
  char buf[256];
  for (const auto& [index, p] : poses) {
    const Eigen::Quaterniond& q = p.orientation;
    std::snprintf(buf, sizeof buf, "%ld,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n", index, p.position.x(), p.position.y(),
                  p.position.z(), q.w(), q.x(), q.y(), q.z());
    out += buf;
  }
  return out;
}

}  // namespace fslab
