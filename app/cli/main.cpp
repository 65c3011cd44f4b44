// fslab-cli: the headless entry point. Each subcommand lives in its own cmd_*.cpp and
// calls the same core functions, with the same option structs, as the GUI.
#include <charconv>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <vector>

#include "app/cli/command.h"
#include "app/cli/console.h"
#include "core/io/euroc.h"
#include "core/io/report.h"
#include "core/util/error.h"

namespace fslab::cli {
namespace {

struct Entry {
  std::string help;
  SetupFn setup;
};

std::map<std::string, Entry>& registry() {
  static std::map<std::string, Entry> r;
  return r;
}

}  // namespace

bool registerCommand(const std::string& name, const std::string& help, SetupFn setup) {
  registry()[name] = Entry{help, std::move(setup)};
  return true;
}

const CLI::Validator& outputPath() {
  static const CLI::Validator v(
      [](const std::string& path) { return path.empty() ? std::string("an output path may not be empty") : std::string(); },
      "");
  return v;
}

// Numbers are checked as text, before CLI11 converts them: CLI11 2.1 turns an integer
// that overflows into the type's largest value (`--frames 99999999999999999999` recorded
// without end) and takes "inf" and "nan" as reals. The option is named by CLI11 in front
// of the message ("--frames: ..."), and main() exits 2.
CLI::Validator integerIn(long long lo, long long hi) {
  const std::string range = std::to_string(lo) + " to " + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        const char* b = text.data() + (!text.empty() && text[0] == '+');
        const char* e = text.data() + text.size();
        long long v = 0;
        const auto [end, ec] = std::from_chars(b, e, v);
        if (ec == std::errc::result_out_of_range) return "'" + text + "' is out of range (" + range + ")";
        if (ec != std::errc() || end != e) return "'" + text + "' is not a whole number";
        if (v < lo || v > hi) return text + " is out of range (" + range + ")";
        return {};
      },
      "INT in " + range);
}

CLI::Validator realIn(double lo, double hi, bool lo_open) {
  auto fmt = [](double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  };
  const std::string range = (lo_open ? "more than " : "") + fmt(lo) + " to " + fmt(hi);
  return CLI::Validator(
      [lo, hi, lo_open, range](std::string& text) -> std::string {
        const char* b = text.data() + (!text.empty() && text[0] == '+');
        const char* e = text.data() + text.size();
        double v = 0;
        const auto [end, ec] = std::from_chars(b, e, v);
        if (ec == std::errc::result_out_of_range) return "'" + text + "' is out of range (" + range + ")";
        if (ec != std::errc() || end != e) return "'" + text + "' is not a number";
        if (!std::isfinite(v)) return "'" + text + "' is not a finite number";
        if (v < lo || v > hi || (lo_open && v == lo))
          return text + " is out of range (" + range + ")";
        return {};
      },
      "NUMBER " + range);
}

std::vector<std::filesystem::path> recordingInputs(const std::string& dir) {
  if (dir.empty()) return {};
  if (recordingLayout(dir) == RecordingLayout::kEuroc) {
    const std::filesystem::path root = *eurocRoot(dir);
    return {root / "cam0" / "data.csv", root / "cam1" / "data.csv"};
  }
  return {std::filesystem::path(dir) / "frames.csv", std::filesystem::path(dir) / "session.json"};
}

std::optional<FrameRange> frameRangeOption(const std::string& frames, const std::string& recording) {
  if (frames.empty()) return std::nullopt;
  if (recording.empty()) throw InputError("--frames is for --recording");
  return parseFrameRange(frames, "--frames");
}

void addFrameRangeOption(CLI::App& sub, std::string* frames) {
  sub.add_option("--frames", *frames,
                 "with --recording: only the frames whose index is in A:B (B not included, either end may be "
                 "left out), to run a long recording in shards (docs/scale-out.md)");
}

}  // namespace fslab::cli

int main(int argc, char** argv) {
  using namespace fslab::cli;
  CLI::App app{"fslab-cli — fisheye stereo floor heights and 3D measurement"};
  app.require_subcommand(1);
  app.set_version_flag("--version", fslab::versionText("fslab-cli"));
  // Before or after the subcommand (fallthrough): `fslab-cli --quiet floor ...` or
  // `fslab-cli floor ... --quiet`.
  app.fallthrough();
  bool quiet = false, verbose = false;
  CLI::Option* quiet_opt =
      app.add_flag("-q,--quiet", quiet, "Only warnings and errors on stderr: no progress, no summaries");
  app.add_flag("-v,--verbose", verbose, "Also each stage's time and the parameters used after defaults")
      ->excludes(quiet_opt);
  std::map<CLI::App*, RunFn> runs;
  std::string names;
  for (auto& [name, entry] : registry()) {
    CLI::App* sub = app.add_subcommand(name, entry.help);
    runs[sub] = entry.setup(*sub);
    names += (names.empty() ? "" : ", ") + name;
  }
  // CLI11 would say "A subcommand is required" for a misspelt one.
  if (argc > 1 && argv[1][0] != '-' && !registry().count(argv[1])) {
    std::cerr << "error: unknown subcommand '" << argv[1] << "'; the subcommands are " << names
              << " (fslab-cli --help)\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  setVerbosity(quiet ? Verbosity::kQuiet : verbose ? Verbosity::kVerbose : Verbosity::kNormal);
  try {
    for (auto& [sub, run] : runs) {
      if (sub->parsed()) return run();
    }
    return 2;
  } catch (const fslab::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const fslab::Cancelled&) {
    std::cerr << "cancelled\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
