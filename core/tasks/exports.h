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
#include "core/io/floor_params.h"
#include "core/objects/objects_pipeline.h"

namespace fslab {

// One row: `Source` is what the writer reads (FloorExportSource, ObjectsExportSource).
template <typename Source>
struct ExportSpec {
  std::string id;         // stable: "heights"
  std::string title;      // "heights CSV": the app's "Export heights CSV" dialog
  std::string menu_text;  // the File menu's entry with its mnemonic: "&heights CSV"
  std::string shortcut;   // the entry's key sequence ("Ctrl+E"), "" for none
  std::string file_name;  // the dialog's default name: "heights.csv"
  std::string filter;     // the dialog's filter: "CSV files (*.csv)"
  std::string cli_flag;   // fslab-cli's option: "--out"
  std::string cli_help;   // its help text
  bool single_frame = false;  // not for `--recording` (the CLI refuses the option)
  // Writes the whole file at `path` (atomically for a final path; the CLI hands it an
  // OutputSet's temporary). InputError naming the path when the source lacks it.
  std::function<void(const Source&, const std::filesystem::path&)> write;

  // fslab's option: "--export-" + id.
  std::string appOption() const { return "export-" + id; }
};

// What the floor exports write: a frame's result with the parameters it ran with, and the
// heights CSV (every frame's rows for a recording, floorHeightsCsv for one frame).
struct FloorExportSource {
  const FloorResult& result;
  const FloorParams& params;
  const std::string& heights_csv;
};
// The heights CSV of one frame, without a frame column (as the CLI without --recording).
std::string floorHeightsCsv(const FloorResult& result);
// heights (--out), grid (--grid-out), rectified-left, rectified-right, disparity.
const std::vector<ExportSpec<FloorExportSource>>& floorExports();

struct ObjectsExportSource {
  const ObjectsResult& result;
  const std::string& objects_csv;  // every frame's rows for a recording, else objectsCsv
};
// objects (--out), cloud (--points-out).
const std::vector<ExportSpec<ObjectsExportSource>>& objectsExports();

// The row with `id`; std::logic_error for none (a programming error).
template <typename Source>
const ExportSpec<Source>& exportSpec(const std::vector<ExportSpec<Source>>& table, const std::string& id) {
  for (const ExportSpec<Source>& e : table)
    if (e.id == id) return e;
  throw std::logic_error("no export '" + id + "'");
}

}  // namespace fslab
