// The files a task's result can be saved as, listed once: `fslab-cli floor` and
// `fslab-cli objects` make their output options from these tables, the app makes its
// File menu's export entries and its --export-* options from them, and every one of
// them writes through the row's writer, so the CLI's file and the app's are the same
// bytes for the same inputs and parameters (docs/architecture.md, "Adding an export").
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/floor/floor_pipeline.h"
#include "core/floor/floor_points.h"
#include "core/floor/height_map.h"
#include "core/floor/profile.h"
#include "core/io/floor_params.h"
#include "core/io/output_frame.h"
#include "core/objects/objects_pipeline.h"
#include "core/util/output_set.h"

namespace fslab {

// Where a row's writer writes: `path` the file itself (an OutputSet's temporary while
// staged), `companions` one path per companion of the row, in its order, and `name` the
// file's final name, for a companion that refers to it (the raster's YAML names its PNG).
struct ExportPaths {
  ExportPaths(std::filesystem::path file)  // a row without companions, at its target
      : path(std::move(file)), name(path.filename().string()) {}
  ExportPaths(std::filesystem::path file, std::vector<std::filesystem::path> others, std::string final_name)
      : path(std::move(file)), companions(std::move(others)), name(std::move(final_name)) {}
  std::filesystem::path path;
  std::vector<std::filesystem::path> companions;
  std::string name;
};

// A file an export writes beside its own, named as it with another extension: the
// raster's YAML (MAP.yaml beside MAP.png). Staged, checked and renamed with it.
struct ExportCompanion {
  std::string extension;  // ".yaml"
  std::string what;       // "YAML": the CLI names it "--raster's YAML" in messages
};

// One row: `Source` is what the writer reads (FloorExportSource, ObjectsExportSource,
// ProfileExportSource).
template <typename Source>
struct ExportSpec {
  std::string id = {};         // stable: "heights"
  std::string title = {};      // "heights CSV": the app's "Export heights CSV" dialog
  std::string menu_text = {};  // the File menu's entry with its mnemonic: "&heights CSV"
  std::string shortcut = {};   // the entry's key sequence ("Ctrl+E"), "" for none
  std::string file_name = {};  // the dialog's default name: "heights.csv"
  std::string filter = {};     // the dialog's filter: "CSV files (*.csv)"
  std::string cli_flag = {};   // fslab-cli's option: "--out"
  std::string cli_help = {};   // its help text
  bool single_frame = false;  // not for `--recording` (the CLI refuses the option)
  // Writes the whole file at `paths.path` and each companion at its path (atomically for
  // a final path; the CLI hands it an OutputSet's temporaries). InputError naming the path
  // when the source lacks it.
  std::function<void(const Source&, const ExportPaths& paths)> write = {};
  std::vector<ExportCompanion> companions = {};  // files written beside it (the raster's YAML)
  // The extensions (lower case) the file is written by, its format chosen from them
  // ({".ply", ".pcd"}); {} for any name. The CLI refuses another before reading anything.
  std::vector<std::string> extensions = {};
  std::string tooltip = {};  // the menu entry's tooltip, "" for none

  // fslab's option: "--export-" + id.
  std::string appOption() const { return "export-" + id; }
  // "" when `path` may be this row's file, else why not ("the floor points PLY/PCD is
  // written as .ply or .pcd ...").
  std::string pathProblem(const std::filesystem::path& path) const;
  // The companions' targets beside `path`: `path` with each companion's extension.
  std::vector<std::filesystem::path> companionPaths(const std::filesystem::path& path) const;
  // Its outputs for a run's OutputSet at `path` ("" when not asked for): {cli_flag, path},
  // then each companion's ("--raster's YAML").
  std::vector<OutputSet::Output> outputs(const std::filesystem::path& path) const;
  // Stages the row's files, declared by outputs(), in `set` (a no-op when not asked for).
  void stage(OutputSet& set, const Source& source) const;
  // Writes the row's files at `path` and beside it together, as a run does: checked
  // first, then all renamed or none (the app's exports, the tests).
  void writeAt(const Source& source, const std::filesystem::path& path) const;
};

// What the floor exports write: a frame's result with the parameters it ran with, and the
// heights CSV (every frame's rows for a recording, floorHeightsCsv for one frame).
struct FloorExportSource {
  const FloorResult& result;
  const FloorParams& params;
  const std::string& heights_csv;
  // Every frame's valid samples for a recording (fslab-cli floor --recording); null: the
  // result's own.
  const FloorPoints* points = nullptr;
  OutputFrame frame = OutputFrame::kFslab;  // of the points' and the raster's coordinates (--z-up)
};
// The heights CSV of one frame, without a frame column (as the CLI without --recording).
std::string floorHeightsCsv(const FloorResult& result);
// heights (--out), grid (--grid-out), rectified-left, rectified-right, disparity,
// points (--points-out), raster (--raster, with its YAML).
const std::vector<ExportSpec<FloorExportSource>>& floorExports();

// What the fused map's exports write (`fslab-cli map`, core/tasks/map_run.h).
struct MapExportSource {
  const HeightMap& map;
  OutputFrame frame = OutputFrame::kFslab;  // of the raster's coordinates (--z-up)
};
// map (--out: MAP.csv, every observed cell), raster (--raster: the reliable cells as a
// 16-bit PNG with its YAML).
const std::vector<ExportSpec<MapExportSource>>& mapExports();

struct ObjectsExportSource {
  const ObjectsResult& result;
  const std::string& objects_csv;  // every frame's rows for a recording, else objectsCsv
};
// objects (--out), cloud (--points-out).
const std::vector<ExportSpec<ObjectsExportSource>>& objectsExports();

// What a view's export writes: the profiles the heights dock shows along the section a -> b.
struct ProfileExportSource {
  const std::vector<NamedProfile>& profiles;
  Eigen::Vector2d a, b;
};
// The views' exports (the app only: no CLI option, cli_flag ""): profile.
const std::vector<ExportSpec<ProfileExportSource>>& viewExports();

// The row with `id`; std::logic_error for none (a programming error).
template <typename Source>
const ExportSpec<Source>& exportSpec(const std::vector<ExportSpec<Source>>& table, const std::string& id) {
  for (const ExportSpec<Source>& e : table)
    if (e.id == id) return e;
  throw std::logic_error("no export '" + id + "'");
}

}  // namespace fslab
