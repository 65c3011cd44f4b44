#include "ui/floor/floor_export.h"

namespace fslab::ui {

void exportFloor(const ExportSpec<FloorExportSource>& spec, const FloorComputation& c,
                 const std::filesystem::path& path, OutputFrame frame) {
  const std::string heights = floorHeightsCsv(c.result);
  spec.writeAt(FloorExportSource{c.result, c.params, heights, nullptr, frame}, path);
}

void exportFloor(const std::string& id, const FloorComputation& c, const std::filesystem::path& path,
                 OutputFrame frame) {
  exportFloor(exportSpec(floorExports(), id), c, path, frame);
}

}  // namespace fslab::ui
