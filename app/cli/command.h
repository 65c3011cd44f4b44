// Subcommands of fslab-cli register themselves here: each app/cli/cmd_*.cpp defines one
// subcommand, adds its options to the CLI11 sub-app and returns the function that runs it.
// Exit codes (spec): 0 success, 2 bad arguments or bad input (InputError), 1 otherwise.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/io/recording.h"

namespace fslab::cli {

using RunFn = std::function<int()>;
using SetupFn = std::function<RunFn(CLI::App& sub)>;

// Called from a static initialiser in each command's file.
bool registerCommand(const std::string& name, const std::string& help, SetupFn setup);

// For every option that names an output: `--out ""` is refused while the arguments are
// parsed (exit 2), since an empty path would otherwise mean "not asked for".
const CLI::Validator& outputPath();

// Numbers checked as text, before CLI11 converts them (CLI11 2.1 turns an integer that
// overflows into the type's largest value and takes "inf" and "nan" as reals): whole
// numbers in [lo, hi], finite reals in [lo, hi] ((lo, hi] with lo_open).
CLI::Validator integerIn(long long lo, long long hi);
CLI::Validator realIn(double lo, double hi, bool lo_open = false);

// The files of a recording folder a run reads (none for an empty path): inputs that no
// output may replace (fslab::OutputSet). A EuRoC folder's: its cameras' data.csv.
std::vector<std::filesystem::path> recordingInputs(const std::string& dir);

// `--frames A:B` of a --recording command (parseFrameRange), or none when not given;
// InputError when given without --recording.
std::optional<FrameRange> frameRangeOption(const std::string& frames, const std::string& recording);

// Adds `--frames A:B` to a --recording command's options.
void addFrameRangeOption(CLI::App& sub, std::string* frames);

}  // namespace fslab::cli
