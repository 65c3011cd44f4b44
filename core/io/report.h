// The --report JSON every subcommand writes (spec, "Command line"): the software
// version, the inputs (paths and SHA-256), the parameters used after defaults, the
// poses used, per-stage timings_ms, and what the subcommand measured. fslab-cli and the
// app (its calibration page) write it through this one class.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/io/rig.h"
#include "core/util/output_set.h"

namespace fslab {

// fslab's version (the project's), as reports and `--version` give it.
const char* softwareVersion();
// fslab's licence as an SPDX identifier (LICENSE; the .deb's copyright file).
const char* softwareLicense();
// What `--version` prints for `program` (fslab or fslab-cli): its name and version, then
// the licence and where its text is.
std::string versionText(const std::string& program);

// A result out of the ordinary (docs/quality.md): on stderr, in the report's `warnings`
// array as {"code", "message", "frame" (from a recording)}, and in the app. The run
// still exits 0: a script checks `warnings`.
struct Warning {
  std::string code;           // stable, for scripts ("low_match", ...)
  std::string message;        // what is out of the ordinary and what to do
  std::optional<long> frame;  // a recording's frame index
};
nlohmann::json warningToJson(const Warning& warning);
// "frame 12: warning low_match: ..." (without "frame N: " when there is no frame).
std::string warningLine(const Warning& warning);
// The codes joined by ';' ("" for none), as the per-frame CSVs hold them.
std::string warningCodes(const std::vector<Warning>& warnings);
// A fraction as warnings word it: 0.123 -> "12.3 %".
std::string percentText(double fraction);

class Report {
 public:
  explicit Report(const std::string& subcommand);
  // Records an input file with its SHA-256 (no-op for an empty path).
  void addInput(const std::string& role, const std::filesystem::path& path);
  void setParameters(const nlohmann::json& params) { doc_["parameters"] = params; }
  // Every camera's pose as {"position": [..], "orientation": [w, x, y, z]}.
  void setPoses(const Rig& rig);
  void addTiming(const std::string& stage, double ms) { doc_["timings_ms"][stage] = ms; }
  // Appends to `warnings`, which exists (empty) after the first call, even with none.
  void addWarnings(const std::vector<Warning>& warnings);
  nlohmann::json& results() { return doc_["results"]; }
  nlohmann::json& doc() { return doc_; }
  const nlohmann::json& doc() const { return doc_; }
  // Atomic write; no-op for an empty path.
  void write(const std::filesystem::path& path) const;
  // Stages the report as `option`'s output of a run (no-op if it was not asked for).
  void write(OutputSet& outputs, const std::string& option) const;

 private:
  nlohmann::json doc_;
};

}  // namespace fslab
