#include "ui/floor/floor_export.h"

#include "core/floor/floor_output.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace fslab::ui {

void exportHeightsCsv(const FloorComputation& c, const std::filesystem::path& path) {
  // A single pair: no frame column, as the CLI without --recording.
  std::string csv = floorCsvHeader(false);
  appendFloorCsvRows(&csv, c.result.samples);
  writeFileAtomic(path, csv);
}

void exportGridCsv(const FloorComputation& c, const std::filesystem::path& path) {
  if (!c.result.grid) throw InputError(path.string() + ": no world-grid height map was computed");
  writeFileAtomic(path, heightGridCsv(*c.result.grid));
}

void exportDisparityPng(const FloorComputation& c, const std::filesystem::path& path) {
  writePngAtomic(path, disparityImage(c.result.disparity, c.params.searchRangePx()));
}

void exportRectifiedLeftPng(const FloorComputation& c, const std::filesystem::path& path) {
  writePngAtomic(path, c.result.rect_left);
}

void exportRectifiedRightPng(const FloorComputation& c, const std::filesystem::path& path) {
  writePngAtomic(path, c.result.rect_right);
}

}  // namespace fslab::ui
