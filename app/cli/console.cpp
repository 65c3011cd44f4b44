#include "app/cli/console.h"

#include <unistd.h>

#include <iostream>
#include <streambuf>

#include "core/io/report.h"
#include "core/pose/pose_json.h"

namespace fslab::cli {
namespace {

Verbosity g_verbosity = Verbosity::kNormal;

class NullBuffer : public std::streambuf {
 protected:
  int overflow(int c) override { return traits_type::not_eof(c); }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

std::ostream& nullStream() {
  static NullBuffer buffer;
  static std::ostream stream(&buffer);
  return stream;
}

constexpr auto kLogLineEvery = std::chrono::seconds(30);

}  // namespace

void setVerbosity(Verbosity v) { g_verbosity = v; }
Verbosity verbosity() { return g_verbosity; }

std::ostream& info() { return g_verbosity == Verbosity::kQuiet ? nullStream() : std::cerr; }

void printReportDetail(const Report& report, const std::string& prefix) {
  if (g_verbosity != Verbosity::kVerbose) return;
  const nlohmann::json& doc = report.doc();
  if (doc.contains("parameters")) std::cerr << prefix << "parameters " << doc["parameters"].dump() << "\n";
  if (doc.contains("timings_ms") && doc["timings_ms"].is_object()) {
    std::cerr << prefix << "timings";
    for (const auto& [stage, ms] : doc["timings_ms"].items()) {
      if (ms.is_number()) std::cerr << " " << stage << " " << static_cast<long long>(ms.get<double>() + 0.5) << " ms";
    }
    std::cerr << "\n";
  }
}

std::string poseText(const PoseResult& result, const std::string& prefix) {
  return g_verbosity == Verbosity::kQuiet ? poseWarningsText(result, prefix) : poseFitsText(result, prefix);
}

Progress::Progress() : tty_(::isatty(STDERR_FILENO) == 1), last_line_(std::chrono::steady_clock::now()) {}

Progress::~Progress() {
  if (open_) finish();
}

void Progress::update(const std::string& text) {
  if (g_verbosity == Verbosity::kQuiet) return;
  last_ = text;
  open_ = true;
  if (tty_) {
    // Blanks over the rest of a longer line before.
    const std::size_t pad = shown_width_ > text.size() ? shown_width_ - text.size() : 0;
    std::cerr << "\r" << text << std::string(pad, ' ') << std::flush;
    shown_width_ = text.size();
    return;
  }
  const auto now = std::chrono::steady_clock::now();
  if (now - last_line_ >= kLogLineEvery) {
    std::cerr << text << "\n" << std::flush;
    last_line_ = now;
  }
}

void Progress::finish(const std::string& text) {
  if (g_verbosity == Verbosity::kQuiet) return;
  const std::string& line = text.empty() ? last_ : text;
  if (tty_ && open_) {
    const std::size_t pad = shown_width_ > line.size() ? shown_width_ - line.size() : 0;
    std::cerr << "\r" << line << std::string(pad, ' ') << "\n" << std::flush;
  } else if (!line.empty()) {
    std::cerr << line << "\n" << std::flush;
  }
  open_ = false;
  shown_width_ = 0;
  last_.clear();
}

}  // namespace fslab::cli
