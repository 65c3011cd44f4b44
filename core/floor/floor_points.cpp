#include "core/floor/floor_points.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <string>

#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace fslab {
namespace fs = std::filesystem;

namespace {

std::string lowerExtension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// The points' records, as both files hold them: x y z height sigma disparity (float32)
// [frame (float64)], packed, little-endian (x86 and ARM are; the headers say so).
std::string records(const FloorPoints& points, OutputFrame frame) {
  const std::size_t size = 24 + (points.with_frame ? 8 : 0);
  std::string data(points.points.size() * size, '\0');
  char* p = data.data();
  for (const FloorPoint& q : points.points) {
    const Eigen::Vector3f xyz = inOutputFrame(frame, q.world);
    const float values[6] = {xyz.x(), xyz.y(), xyz.z(), q.height, q.sigma, q.disparity};
    std::memcpy(p, values, 24);
    if (points.with_frame) {
      const double f = static_cast<double>(q.frame);
      std::memcpy(p + 24, &f, 8);
    }
    p += size;
  }
  return data;
}

const char* frameComment(OutputFrame frame) {
  switch (frame) {
    case OutputFrame::kFslab: return "fslab world, m, +Y up";
    case OutputFrame::kRosZUp: return "ROS z up, m: x = fslab Z, y = fslab X, z = fslab Y";
  }
  return "";
}

}  // namespace

void appendFloorPoints(FloorPoints* out, const std::vector<FloorSample>& samples, std::optional<std::int64_t> frame) {
  if (frame) out->with_frame = true;
  for (const FloorSample& s : samples) {
    if (!s.valid) continue;
    out->points.push_back({s.point.cast<float>(), float(s.point.y()), float(s.sigma), float(s.disparity),
                           frame.value_or(0)});
  }
}

void writeFloorPointsPly(const fs::path& path, const FloorPoints& points, OutputFrame frame) {
  std::string data = std::string("ply\nformat binary_little_endian 1.0\ncomment fslab floor points (") +
                     frameComment(frame) + ")\nelement vertex " + std::to_string(points.points.size()) +
                     "\nproperty float x\nproperty float y\nproperty float z\nproperty float scalar_height\n"
                     "property float scalar_sigma\nproperty float scalar_disparity\n" +
                     (points.with_frame ? "property double scalar_frame\n" : "") + "end_header\n";
  writeFileAtomic(path, data + records(points, frame));
}

void writeFloorPointsPcd(const fs::path& path, const FloorPoints& points, OutputFrame frame) {
  const std::string n = std::to_string(points.points.size());
  const bool f = points.with_frame;
  const std::string header = std::string("# .PCD v0.7 - Point Cloud Data file format\n# fslab floor points (") +
                             frameComment(frame) + ")\nVERSION 0.7\nFIELDS x y z height sigma disparity" +
                             (f ? " frame" : "") + "\nSIZE 4 4 4 4 4 4" + (f ? " 8" : "") +
                             "\nTYPE F F F F F F" + (f ? " F" : "") + "\nCOUNT 1 1 1 1 1 1" + (f ? " 1" : "") +
                             "\nWIDTH " + n + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + n +
                             "\nDATA binary\n";
  writeFileAtomic(path, header + records(points, frame));
}

const std::vector<std::string>& floorPointsExtensions() {
  static const std::vector<std::string> extensions{".ply", ".pcd"};
  return extensions;
}

void writeFloorPoints(const fs::path& path, const FloorPoints& points, OutputFrame frame) {
  const std::string ext = lowerExtension(path);
  if (ext == ".ply") writeFloorPointsPly(path, points, frame);
  else if (ext == ".pcd") writeFloorPointsPcd(path, points, frame);
  else throw InputError(path.string() + ": a point cloud is written as .ply or .pcd, not '" + ext + "'");
}

}  // namespace fslab
