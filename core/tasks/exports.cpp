#include "core/tasks/exports.h"

#include "core/floor/floor_output.h"
#include "core/io/image_io.h"
#include "core/objects/objects_output.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace fslab {
namespace fs = std::filesystem;

std::string floorHeightsCsv(const FloorResult& result) {
  std::string csv = floorCsvHeader(false);
  appendFloorCsvRows(&csv, result.samples);
  return csv;
}

const std::vector<ExportSpec<FloorExportSource>>& floorExports() {
  using S = FloorExportSource;
  static const std::vector<ExportSpec<S>> table{
      {"heights", "heights CSV", "&heights CSV", "Ctrl+E", "heights.csv", "CSV files (*.csv)", "--out", "heights CSV",
       false, [](const S& s, const fs::path& path) { writeFileAtomic(path, s.heights_csv); }},
      {"grid", "grid CSV", "&grid CSV", "", "grid.csv", "CSV files (*.csv)", "--grid-out", "world-grid height map CSV",
       true,
       [](const S& s, const fs::path& path) {
         if (!s.result.grid) throw InputError(path.string() + ": no world-grid height map was computed");
         writeFileAtomic(path, heightGridCsv(*s.result.grid));
       }},
      {"rectified-left", "rectified left PNG", "rectified &left PNG", "", "rectified-left.png", "PNG images (*.png)",
       "--rectified-left", "left rectified image PNG", true,
       [](const S& s, const fs::path& path) { writePngAtomic(path, s.result.rect_left); }},
      {"rectified-right", "rectified right PNG", "rectified &right PNG", "", "rectified-right.png",
       "PNG images (*.png)", "--rectified-right", "right rectified image PNG", true,
       [](const S& s, const fs::path& path) { writePngAtomic(path, s.result.rect_right); }},
      {"disparity", "disparity PNG", "&disparity PNG", "", "disparity.png", "PNG images (*.png)", "--disparity",
       "disparity image PNG (the floor-plane rectification paper, Fig. 8(c))", true,
       [](const S& s, const fs::path& path) {
         writePngAtomic(path, disparityImage(s.result.disparity, s.params.searchRangePx()));
       }},
  };
  return table;
}

const std::vector<ExportSpec<ObjectsExportSource>>& objectsExports() {
  using S = ObjectsExportSource;
  static const std::vector<ExportSpec<S>> table{
      {"objects", "objects CSV", "&objects CSV", "", "objects.csv", "CSV files (*.csv)", "--out", "objects CSV", false,
       [](const S& s, const fs::path& path) { writeFileAtomic(path, s.objects_csv); }},
      {"cloud", "labelled cloud PLY", "labelled &cloud PLY", "", "cloud.ply", "PLY files (*.ply)", "--points-out",
       "labelled point cloud PLY", false,
       [](const S& s, const fs::path& path) {
         writeLabelledCloudPly(path, s.result.measurement.cloud, s.result.labels);
       }},
  };
  return table;
}

}  // namespace fslab
