#include "core/io/report.h"

#include <chrono>
#include <cstdio>
#include <ctime>

#include "core/util/atomic_file.h"
#include "core/util/sha256.h"

namespace fslab {

const char* softwareVersion() { return FSLAB_VERSION; }

const char* softwareLicense() { return "Apache-2.0"; }

std::string versionText(const std::string& program) {
  return program + " " + softwareVersion() + "\nLicence: " + softwareLicense() +
         " (the file LICENSE; installed as /usr/share/doc/fslab/LICENSE)";
}

Report::Report(const std::string& subcommand) {
  doc_["format"] = "fslab.report.v1";
  doc_["subcommand"] = subcommand;
  doc_["software"] = {{"name", "fslab"}, {"version", softwareVersion()}};
  const std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  doc_["created"] = buf;
  doc_["inputs"] = nlohmann::json::array();
  doc_["timings_ms"] = nlohmann::json::object();
  doc_["results"] = nlohmann::json::object();
}

void Report::addInput(const std::string& role, const std::filesystem::path& path) {
  if (path.empty()) return;
  doc_["inputs"].push_back({{"role", role}, {"path", path.string()}, {"sha256", sha256File(path)}});
}

void Report::setPoses(const Rig& rig) {
  nlohmann::json poses = nlohmann::json::object();
  for (const RigCamera& cam : rig.cameras) {
    if (!cam.pose) continue;
    const auto& q = cam.pose->orientation;
    poses[cam.name] = {{"position", {cam.pose->position.x(), cam.pose->position.y(), cam.pose->position.z()}},
                       {"orientation", {q.w(), q.x(), q.y(), q.z()}}};
  }
  doc_["poses"] = poses;
}

nlohmann::json warningToJson(const Warning& w) {
  nlohmann::json j{{"code", w.code}, {"message", w.message}};
  if (w.frame) j["frame"] = *w.frame;
  return j;
}

std::string warningLine(const Warning& w) {
  return (w.frame ? "frame " + std::to_string(*w.frame) + ": " : std::string()) + "warning " + w.code + ": " +
         w.message;
}

std::string percentText(double fraction) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", 100.0 * fraction);
  return buf;
}

std::string warningCodes(const std::vector<Warning>& warnings) {
  std::string out;
  for (const Warning& w : warnings) out += (out.empty() ? "" : ";") + w.code;
  return out;
}

void Report::addWarnings(const std::vector<Warning>& warnings) {
  nlohmann::json& list = doc_["warnings"];
  if (!list.is_array()) list = nlohmann::json::array();
  for (const Warning& w : warnings) list.push_back(warningToJson(w));
}

void Report::write(const std::filesystem::path& path) const {
  if (path.empty()) return;
  writeFileAtomic(path, doc_.dump(2) + "\n");
}

void Report::write(OutputSet& outputs, const std::string& option) const {
  outputs.write(option, doc_.dump(2) + "\n");
}

}  // namespace fslab
