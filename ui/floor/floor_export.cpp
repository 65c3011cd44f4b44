#include "ui/floor/floor_export.h"

namespace fslab::ui {

void exportFloor(const ExportSpec<FloorExportSource>& spec, const FloorComputation& c,
                 const std::filesystem::path& path) {
  const std::string heights = floorHeightsCsv(c.result);
  spec.write(FloorExportSource{c.result, c.params, heights}, path);
}

void exportFloor(const std::string& id, const FloorComputation& c, const std::filesystem::path& path) {
  exportFloor(exportSpec(floorExports(), id), c, path);
}

}  // namespace fslab::ui
