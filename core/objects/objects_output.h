// Output files of the objects pipeline (spec, "Object output — CSV"): the objects CSV
// and the labelled point cloud as PLY. The CLI and the GUI's export write through these.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/io/report.h"
#include "core/objects/objects_pipeline.h"

namespace fslab {

// Header `id,X,Z,angle_deg,major,minor,height,points,volume` (with a leading `frame`
// column when with_frame). Metres with 4 decimals (0.1 mm), degrees with 2, m^3 with 4.
std::string objectsCsvHeader(bool with_frame);
void appendObjectsCsvRows(std::string* out, const std::vector<ObjectModel>& objects,
                          std::optional<long> frame = std::nullopt);
// The whole CSV of one frame (no frame column): what `fslab-cli objects --out` writes for
// a pair or a mixed frame, and the GUI's export.
std::string objectsCsv(const std::vector<ObjectModel>& objects);

// The per-frame CSV of a recording (`--frames-out`): header
// `frame,t_ns,matched_fraction,points,objects,warnings`, warnings the codes joined by ';'.
std::string objectsFramesCsvHeader();
void appendObjectsFramesCsvRow(std::string* out, long frame, std::int64_t t_ns, const ObjectsResult& result,
                               const std::vector<Warning>& warnings);

// Binary little-endian PLY: vertex x y z (float, world m), label (int: object id >= 1,
// 0 background, -1 above the background but dropped by clustering), u v (float, the
// left camera's full-frame pixel). Written atomically.
void writeLabelledCloudPly(const std::filesystem::path& path, const PointCloud& cloud,
                           const std::vector<int>& labels);

// Reads such a file back (for tests and tools): points, labels, pixels.
void readLabelledCloudPly(const std::filesystem::path& path, PointCloud* cloud, std::vector<int>* labels);

}  // namespace fslab
