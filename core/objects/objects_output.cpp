#include "core/objects/objects_output.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace fslab {

std::string objectsCsvHeader(bool with_frame) {
  return std::string(with_frame ? "frame," : "") + "id,X,Z,angle_deg,major,minor,height,points,volume\n";
}

std::string objectsFramesCsvHeader() { return "frame,t_ns,matched_fraction,points,objects,warnings\n"; }

void appendObjectsFramesCsvRow(std::string* out, long frame, std::int64_t t_ns, const ObjectsResult& result,
                               const std::vector<Warning>& warnings) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%ld,%lld,%.6f,%zu,%zu,", frame, static_cast<long long>(t_ns),
                result.measurement.matched_fraction, result.measurement.cloud.size(), result.objects.size());
  out->append(buf).append(warningCodes(warnings)).push_back('\n');
}

void appendObjectsCsvRows(std::string* out, const std::vector<ObjectModel>& objects,
                          std::optional<long> frame) {
  char buf[256];
  for (const ObjectModel& o : objects) {
    if (frame) *out += std::to_string(*frame) + ",";
    std::snprintf(buf, sizeof buf, "%d,%.4f,%.4f,%.2f,%.4f,%.4f,%.4f,%d,%.4f\n", o.id, o.x, o.z,
                  o.angle_deg, o.major, o.minor, o.height, o.points, o.volume);
    *out += buf;
  }
}

std::string objectsCsv(const std::vector<ObjectModel>& objects) {
  std::string csv = objectsCsvHeader(false);
  appendObjectsCsvRows(&csv, objects);
  return csv;
}

void writeLabelledCloudPly(const std::filesystem::path& path, const PointCloud& cloud,
                           const std::vector<int>& labels) {
  if (labels.size() != cloud.size()) throw std::invalid_argument("writeLabelledCloudPly: one label per point");
  std::string data = "ply\nformat binary_little_endian 1.0\ncomment fslab objects cloud (world m, +Y up)\n"
                     "element vertex " + std::to_string(cloud.size()) +
                     "\nproperty float x\nproperty float y\nproperty float z\nproperty int label\n"
                     "property float u\nproperty float v\nend_header\n";
  const std::size_t header = data.size();
  data.resize(header + cloud.size() * 24);
  char* p = data.data() + header;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    // x86 and ARM are little-endian; the PLY says so.
    const float xyz[3] = {float(cloud.points[i].x()), float(cloud.points[i].y()), float(cloud.points[i].z())};
    const std::int32_t label = labels[i];
    const float uv[2] = {cloud.image_uv[i].x(), cloud.image_uv[i].y()};
    std::memcpy(p, xyz, 12);
    std::memcpy(p + 12, &label, 4);
    std::memcpy(p + 16, uv, 8);
    p += 24;
  }
  writeFileAtomic(path, data);
}

void readLabelledCloudPly(const std::filesystem::path& path, PointCloud* cloud, std::vector<int>* labels) {
  const std::string data = readFile(path);
  const std::size_t end = data.find("end_header\n");
  if (data.rfind("ply\n", 0) != 0 || end == std::string::npos) throw InputError(path.string() + ": not a PLY file");
  std::istringstream header(data.substr(0, end));
  std::string line;
  std::size_t n = 0;
  while (std::getline(header, line)) {
    if (line.rfind("element vertex ", 0) == 0) n = std::stoul(line.substr(15));
  }
  const std::size_t start = end + 11;
  if (data.size() != start + n * 24) throw InputError(path.string() + ": truncated PLY");
  *cloud = PointCloud{};
  labels->clear();
  const char* p = data.data() + start;
  for (std::size_t i = 0; i < n; ++i, p += 24) {
    float xyz[3], uv[2];
    std::int32_t label;
    std::memcpy(xyz, p, 12);
    std::memcpy(&label, p + 12, 4);
    std::memcpy(uv, p + 16, 8);
    cloud->points.emplace_back(xyz[0], xyz[1], xyz[2]);
    cloud->image_uv.emplace_back(uv[0], uv[1]);
    cloud->rect_uv.emplace_back(0.f, 0.f);
    labels->push_back(label);
  }
}

}  // namespace fslab
