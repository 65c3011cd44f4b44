// The GUI's floor exports: the rows of the exports table (core/tasks/exports.h,
// floorExports()) written for the latest computation, through the writers `fslab-cli
// floor` uses (--out, --grid-out, --rectified-left/right, --disparity, --points-out,
// --raster), so they are byte-identical for the same inputs and parameters. Each export's
// files are written together (the raster's PNG and YAML: both or neither); errors are
// InputError naming the path (the grid's when the computation has none).
#pragma once

#include <filesystem>
#include <string>

#include "core/tasks/exports.h"
#include "ui/floor/floor_controller.h"

namespace fslab::ui {

// A single pair: the heights CSV without a frame column, as the CLI without --recording.
// `frame`: of the points' and the raster's coordinates (the CLI's --z-up, the app's).
void exportFloor(const ExportSpec<FloorExportSource>& spec, const FloorComputation& c,
                 const std::filesystem::path& path, OutputFrame frame = OutputFrame::kFslab);
// The row with `id` ("heights", "grid", "rectified-left", "rectified-right", "disparity",
// "points", "raster").
void exportFloor(const std::string& id, const FloorComputation& c, const std::filesystem::path& path,
                 OutputFrame frame = OutputFrame::kFslab);

}  // namespace fslab::ui
