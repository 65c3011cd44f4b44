// The GUI's floor exports: the files `fslab-cli floor` writes (--out, --grid-out,
// --disparity), through the same core functions (core/floor/floor_output.h), so they are
// byte-identical for the same inputs and parameters. Each write is atomic; errors are
// InputError naming the path.
#pragma once

#include <filesystem>

#include "ui/floor/floor_controller.h"

namespace fslab::ui {

void exportHeightsCsv(const FloorComputation& c, const std::filesystem::path& path);
// Throws InputError when the computation has no grid.
void exportGridCsv(const FloorComputation& c, const std::filesystem::path& path);
void exportDisparityPng(const FloorComputation& c, const std::filesystem::path& path);
// --rectified-left / --rectified-right.
void exportRectifiedLeftPng(const FloorComputation& c, const std::filesystem::path& path);
void exportRectifiedRightPng(const FloorComputation& c, const std::filesystem::path& path);

}  // namespace fslab::ui
