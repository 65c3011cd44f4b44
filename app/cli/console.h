// What fslab-cli says on stderr while it runs, by verbosity (docs/formats.md, "Command
// line"): `--quiet` keeps only warnings and errors, the default adds what each command
// measured (the fits, the summary line) and its progress, `--verbose` adds each stage's
// time and the parameters used after defaults. Results never go here: they are the
// outputs. Warnings and errors always go straight to std::cerr.
#pragma once

#include <chrono>
#include <ostream>
#include <string>

namespace fslab {
class Report;
struct PoseResult;
}

namespace fslab::cli {

enum class Verbosity { kQuiet, kNormal, kVerbose };

void setVerbosity(Verbosity v);
Verbosity verbosity();

// std::cerr unless --quiet (then a stream that drops everything).
std::ostream& info();

// With --verbose: the report's parameters (one JSON line) and its stage timings, each
// line starting with `prefix` ("floor: "). Nothing otherwise.
void printReportDetail(const Report& report, const std::string& prefix);

// A pose's fits and warnings (poseFitsText), or with --quiet its warnings alone.
std::string poseText(const PoseResult& result, const std::string& prefix);

// A progress line. On a terminal each update rewrites the line ("\r"); elsewhere (a log
// file, a pipe) only an update at least 30 s after the last one written is a line of its
// own, and finish() writes the last state, so a log holds a few whole lines instead of
// one line of carriage returns. Nothing with --quiet.
class Progress {
 public:
  Progress();
  ~Progress();  // finish() if not yet finished
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void update(const std::string& text);
  // Ends the line with `text` (or the last update if empty).
  void finish(const std::string& text = {});

 private:
  bool tty_;
  bool open_ = false;  // an update is on the terminal's line / held for the log
  std::size_t shown_width_ = 0;
  std::string last_;
  std::chrono::steady_clock::time_point last_line_;
};

}  // namespace fslab::cli
