// fslab-cli cameras: the Aravis (GigE Vision, USB3 Vision) and V4L2 devices this machine
// sees, with what `record --source` needs to name them. The list goes to stdout (as
// text, or JSON with --json); nothing found is not an error.
#include <iostream>

#include <nlohmann/json.hpp>

#include "app/cli/command.h"
#include "core/capture/aravis_camera.h"
#include "core/capture/v4l2_camera.h"

namespace fslab::cli {
namespace {

int runCameras(bool as_json) {
  const auto aravis = listAravisCameras();
  const auto v4l2 = listV4l2Devices();
  if (as_json) {
    nlohmann::json j = {{"aravis", nlohmann::json::array()}, {"v4l2", nlohmann::json::array()}};
    for (const auto& d : aravis)
      j["aravis"].push_back({{"id", d.id}, {"vendor", d.vendor}, {"model", d.model}, {"serial", d.serial},
                             {"protocol", d.protocol}, {"address", d.address}});
    for (const auto& d : v4l2) {
      nlohmann::json formats = nlohmann::json::array();
      for (const auto& f : d.formats) {
        nlohmann::json sizes = nlohmann::json::array();
        for (auto [w, h] : f.sizes) sizes.push_back({w, h});
        formats.push_back({{"fourcc", f.fourcc}, {"description", f.description}, {"supported", f.supported},
                           {"sizes", sizes}});
      }
      j["v4l2"].push_back({{"path", d.path}, {"driver", d.driver}, {"card", d.card}, {"bus", d.bus},
                           {"capture", d.capture}, {"formats", formats}});
    }
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << "Aravis (source aravis:LEFT_ID,RIGHT_ID or aravis-mixed:ID):\n";
  if (aravis.empty()) std::cout << "  none found\n";
  for (const auto& d : aravis)
    std::cout << "  " << d.id << "  " << d.protocol << " " << d.address << "  (" << d.vendor << " " << d.model
              << ", serial " << d.serial << ")\n";
  std::cout << "V4L2 (source v4l2:/dev/videoA,/dev/videoB or v4l2-mixed:/dev/videoN):\n";
  int shown = 0;
  for (const auto& d : v4l2) {
    if (!d.capture) continue;
    ++shown;
    std::cout << "  " << d.path << "  " << d.card << " (" << d.driver << ", " << d.bus << ")\n";
    for (const auto& f : d.formats) {
      std::cout << "    " << f.fourcc << (f.supported ? "" : " (not supported)") << "  " << f.description;
      for (std::size_t i = 0; i < f.sizes.size() && i < 8; ++i)
        std::cout << (i ? ", " : "  ") << f.sizes[i].first << "x" << f.sizes[i].second;
      if (f.sizes.size() > 8) std::cout << ", ...";
      std::cout << "\n";
    }
  }
  if (!shown) std::cout << "  none found\n";
  return 0;
}

const bool registered = registerCommand("cameras", "List the Aravis and V4L2 cameras found", [](CLI::App& sub) {
  auto as_json = std::make_shared<bool>(false);
  sub.add_flag("--json", *as_json, "Print the list as JSON");
  return [as_json] { return runCameras(*as_json); };
});

}  // namespace
}  // namespace fslab::cli
