// Subcommands of fslab-cli register themselves here: each app/cli/cmd_*.cpp defines one
// subcommand, adds its options to the CLI11 sub-app and returns the function that runs it.
// Exit codes (spec): 0 success, 2 bad arguments or bad input (InputError), 1 otherwise.
#pragma once

#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace fslab::cli {

using RunFn = std::function<int()>;
using SetupFn = std::function<RunFn(CLI::App& sub)>;

// Called from a static initialiser in each command's file.
bool registerCommand(const std::string& name, const std::string& help, SetupFn setup);

}  // namespace fslab::cli
