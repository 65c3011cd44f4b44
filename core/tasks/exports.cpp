#include "core/tasks/exports.h"

#include <algorithm>
#include <cctype>

#include "core/floor/floor_output.h"
#include "core/floor/height_raster.h"
#include "core/io/image_io.h"
#include "core/objects/objects_output.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace fslab {
namespace fs = std::filesystem;

template <typename Source>
std::string ExportSpec<Source>::pathProblem(const fs::path& path) const {
  if (extensions.empty() || path.empty()) return "";
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (std::find(extensions.begin(), extensions.end(), ext) != extensions.end()) return "";
  std::string list;
  for (const std::string& e : extensions) list += (list.empty() ? "" : " or ") + e;
  return "the " + title + " is written as " + list + " (chosen by the name's extension)";
}

template <typename Source>
std::vector<fs::path> ExportSpec<Source>::companionPaths(const fs::path& path) const {
  std::vector<fs::path> paths;
  for (const ExportCompanion& c : companions) paths.push_back(fs::path(path).replace_extension(c.extension));
  return paths;
}

template <typename Source>
std::vector<OutputSet::Output> ExportSpec<Source>::outputs(const fs::path& path) const {
  std::vector<OutputSet::Output> list{{cli_flag, path}};
  const std::vector<fs::path> beside = path.empty() ? std::vector<fs::path>(companions.size()) : companionPaths(path);
  for (std::size_t i = 0; i < companions.size(); ++i) list.push_back({cli_flag + "'s " + companions[i].what, beside[i]});
  return list;
}

namespace {

// Stages `spec`'s files in `set` under `options` (its file's, then each companion's);
// `name` is the file's final name.
template <typename Source>
void stageFiles(const ExportSpec<Source>& spec, OutputSet& set, const std::vector<std::string>& options,
                const std::string& name, const Source& source) {
  set.write(options, [&](const std::vector<fs::path>& tmps) {
    spec.write(source, ExportPaths(tmps[0], std::vector<fs::path>(tmps.begin() + 1, tmps.end()), name));
  });
}

}  // namespace

template <typename Source>
void ExportSpec<Source>::stage(OutputSet& set, const Source& source) const {
  std::vector<std::string> options;
  for (const OutputSet::Output& o : outputs({})) options.push_back(o.option);
  const std::string name = set.wanted(cli_flag) ? set.path(cli_flag).filename().string() : std::string();
  stageFiles(*this, set, options, name, source);
}

template <typename Source>
void ExportSpec<Source>::writeAt(const Source& source, const fs::path& path) const {
  if (const std::string problem = pathProblem(path); !problem.empty())
    throw InputError(path.string() + ": " + problem);
  // Named as the app names a file: by its path, a companion by what it is ("YAML PATH: ...").
  std::vector<OutputSet::Output> files = outputs(path);
  std::vector<std::string> options;
  for (std::size_t i = 0; i < files.size(); ++i) {
    files[i].option = i == 0 ? "" : companions[i - 1].what;
    options.push_back(files[i].option);
  }
  OutputSet set(files, {});
  stageFiles(*this, set, options, path.filename().string(), source);
  set.commit();
}

template struct ExportSpec<FloorExportSource>;
template struct ExportSpec<ObjectsExportSource>;
template struct ExportSpec<MapExportSource>;
template struct ExportSpec<ProfileExportSource>;

std::string floorHeightsCsv(const FloorResult& result) {
  std::string csv = floorCsvHeader(false);
  appendFloorCsvRows(&csv, result.samples);
  return csv;
}

const std::vector<ExportSpec<FloorExportSource>>& floorExports() {
  using S = FloorExportSource;
  static const std::vector<ExportSpec<S>> table{
      {"heights", "heights CSV", "&heights CSV", "Ctrl+E", "heights.csv", "CSV files (*.csv)", "--out", "heights CSV",
       false, [](const S& s, const ExportPaths& p) { writeFileAtomic(p.path, s.heights_csv); }},
      {"grid", "grid CSV", "&grid CSV", "", "grid.csv", "CSV files (*.csv)", "--grid-out", "world-grid height map CSV",
       true,
       [](const S& s, const ExportPaths& p) {
         if (!s.result.grid) throw InputError(p.path.string() + ": no world-grid height map was computed");
         writeFileAtomic(p.path, heightGridCsv(*s.result.grid));
       }},
      {"rectified-left", "rectified left PNG", "rectified &left PNG", "", "rectified-left.png", "PNG images (*.png)",
       "--rectified-left", "left rectified image PNG", true,
       [](const S& s, const ExportPaths& p) { writePngAtomic(p.path, s.result.rect_left); }},
      {"rectified-right", "rectified right PNG", "rectified &right PNG", "", "rectified-right.png",
       "PNG images (*.png)", "--rectified-right", "right rectified image PNG", true,
       [](const S& s, const ExportPaths& p) { writePngAtomic(p.path, s.result.rect_right); }},
      {"disparity", "disparity PNG", "&disparity PNG", "", "disparity.png", "PNG images (*.png)", "--disparity",
       "disparity image PNG (the floor-plane rectification paper, Fig. 8(c))", true,
       [](const S& s, const ExportPaths& p) {
         writePngAtomic(p.path, disparityImage(s.result.disparity, s.params.searchRangePx()));
       }},
      {.id = "points",
       .title = "floor points PLY/PCD",
       .menu_text = "floor poi&nts PLY/PCD",
       .file_name = "points.ply",
       .filter = "PLY files (*.ply);;PCD files (*.pcd)",
       .cli_flag = "--points-out",
       .cli_help = "valid height samples as a point cloud: CLOUD.ply (binary, scalar_height/sigma/disparity) or "
                   "CLOUD.pcd (PCL, binary)",
       .write =
           [](const S& s, const ExportPaths& p) {
             if (s.points) return writeFloorPoints(p.path, *s.points, s.frame);
             FloorPoints points;
             appendFloorPoints(&points, s.result.samples);
             writeFloorPoints(p.path, points, s.frame);
           },
       .extensions = floorPointsExtensions()},
      {.id = "raster",
       .title = "height raster PNG",
       .menu_text = "h&eight raster PNG",
       .file_name = "raster.png",
       .filter = "PNG images (*.png)",
       .cli_flag = "--raster",
       .cli_help = "world-grid heights as a 16-bit PNG with MAP.yaml beside it (ROS map_server / grid_map)",
       .single_frame = true,
       .write =
           [](const S& s, const ExportPaths& p) {
             if (!s.result.grid) throw InputError(p.path.string() + ": no world-grid height map was computed");
             if (p.companions.size() != 1) throw std::logic_error("the raster export needs its YAML's path");
             writeHeightRaster(p.path, p.companions[0], heightRaster(*s.result.grid, s.frame), p.name);
           },
       .companions = {{".yaml", "YAML"}},
       .extensions = {".png"},
       .tooltip = "The world-grid heights as a 16-bit PNG and, beside it, its YAML (resolution, origin, height "
                  "scale; docs/formats.md)"},
  };
  return table;
}

const std::vector<ExportSpec<MapExportSource>>& mapExports() {
  using S = MapExportSource;
  static const std::vector<ExportSpec<S>> table{
      {.id = "map",
       .title = "fused map CSV",
       .menu_text = "fused &map CSV",
       .file_name = "map.csv",
       .filter = "CSV files (*.csv)",
       .cli_flag = "--out",
       .cli_help = "fused map CSV: X,Z,count,height,sigma,min,max, one row per observed cell",
       .write = [](const S& s, const ExportPaths& p) { writeFileAtomic(p.path, heightMapCsv(s.map.cells())); }},
      {.id = "raster",
       .title = "fused map raster PNG",
       .menu_text = "fused map &raster PNG",
       .file_name = "map.png",
       .filter = "PNG images (*.png)",
       .cli_flag = "--raster",
       .cli_help = "the reliable cells' heights as a 16-bit PNG with MAP.yaml beside it (ROS map_server / grid_map)",
       .write =
           [](const S& s, const ExportPaths& p) {
             const HeightGrid grid = s.map.reliableGrid();
             if (grid.cells.empty())
               throw InputError(p.path.string() + ": no cell of the map was seen " +
                                std::to_string(s.map.options().min_count) + " times: the raster would be empty");
             if (p.companions.size() != 1) throw std::logic_error("the raster export needs its YAML's path");
             writeHeightRaster(p.path, p.companions[0], heightRaster(grid, s.frame), p.name);
           },
       .companions = {{".yaml", "YAML"}},
       .extensions = {".png"},
       .tooltip = "The fused map's reliable cells as a 16-bit PNG and, beside it, its YAML (docs/formats.md)"},
  };
  return table;
}

const std::vector<ExportSpec<ObjectsExportSource>>& objectsExports() {
  using S = ObjectsExportSource;
  static const std::vector<ExportSpec<S>> table{
      {"objects", "objects CSV", "&objects CSV", "", "objects.csv", "CSV files (*.csv)", "--out", "objects CSV", false,
       [](const S& s, const ExportPaths& p) { writeFileAtomic(p.path, s.objects_csv); }},
      {"cloud", "labelled cloud PLY", "labelled &cloud PLY", "", "cloud.ply", "PLY files (*.ply)", "--points-out",
       "labelled point cloud PLY", false,
       [](const S& s, const ExportPaths& p) {
         writeLabelledCloudPly(p.path, s.result.measurement.cloud, s.result.labels);
       }},
  };
  return table;
}

const std::vector<ExportSpec<ProfileExportSource>>& viewExports() {
  using S = ProfileExportSource;
  static const std::vector<ExportSpec<S>> table{
      {.id = "profile",
       .title = "profile CSV",
       .menu_text = "&profile CSV",
       .file_name = "profile.csv",
       .filter = "CSV files (*.csv)",
       .write = [](const S& s, const ExportPaths& p) { writeProfileCsv(p.path, s.profiles, s.a, s.b); },
       .tooltip = "The profile shown in the heights dock, every series, as CSV (docs/formats.md)"},
  };
  return table;
}

}  // namespace fslab
