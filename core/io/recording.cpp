#include "core/io/recording.h"

#include <charconv>
#include <cstdio>
#include <sstream>
#include <string>

#include "core/io/euroc.h"
#include "core/io/image_io.h"
#include "core/io/json_reader.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/limits.h"

namespace fslab {
namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') { out.push_back(cur); cur.clear(); }
    else if (c != '\r') cur.push_back(c);
  }
  out.push_back(cur);
  return out;
}

template <typename T>
T parseInt(const std::string& s, const std::string& where, const char* field) {
  T value{};
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || ptr != s.data() + s.size())
    throw InputError(where + ": " + field + ": not an integer: '" + s + "'");
  return value;
}

// An image path of frames.csv: relative to the folder and inside it (spec, "Recording
// folder"), so that a hand-edited row cannot name /etc/passwd or ../../elsewhere.
std::filesystem::path imagePath(const std::filesystem::path& dir, const std::string& field,
                                const std::string& where, const char* column) {
  const std::filesystem::path rel(field);
  if (field.empty()) throw InputError(where + ": " + column + ": empty image path");
  if (rel.has_root_path()) {
    throw InputError(where + ": " + column + ": '" + field + "' is absolute; image paths are relative to the folder");
  }
  for (const auto& part : rel) {
    if (part == "..") {
      throw InputError(where + ": " + column + ": '" + field + "' leaves the recording folder ('..')");
    }
  }
  return dir / rel;
}

// Timestamps are nanoseconds since the Unix epoch; one before the previous row's in its
// column is a step of the clock (header).
void checkTime(std::int64_t t, std::int64_t* last, bool first, long index, const std::string& where,
               const char* column, std::vector<ClockStep>* steps) {
  if (t < 0) throw InputError(where + ": " + column + ": " + std::to_string(t) + " is negative (ns since the Unix epoch)");
  if (!first && t < *last) steps->push_back({index, column, *last, t});
  *last = t;
}

}  // namespace

std::optional<RecordingLayout> recordingLayout(const std::filesystem::path& dir) {
  std::error_code ec;
  if (std::filesystem::exists(dir / "frames.csv", ec)) return RecordingLayout::kFslab;
  if (eurocRoot(dir)) return RecordingLayout::kEuroc;
  return std::nullopt;
}

Recording readRecording(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw InputError(dir.string() + ": not a recording folder");
  if (recordingLayout(dir) == RecordingLayout::kEuroc) return readEuroc(dir);
  Recording rec;
  rec.dir = dir;
  const fs::path session = dir / "session.json";
  if (fs::exists(session)) rec.session = parseJsonFile(session);
  const fs::path csv_path = dir / "frames.csv";
  limits::checkFileSize(csv_path, limits::kMaxCsvFileBytes);
  const std::string text = readFile(csv_path);
  std::vector<std::string> lines;
  {
    std::string cur;
    for (char c : text) {
      if (c == '\n') { lines.push_back(cur); cur.clear(); } else cur.push_back(c);
    }
    // An unterminated last line was being written when the recording stopped.
  }
  if (lines.empty()) throw InputError(csv_path.string() + ": empty (no header)");
  std::string h = lines[0];
  if (!h.empty() && h.back() == '\r') h.pop_back();
  if (h == kStereoFramesHeader) rec.mixed = false;
  else if (h == kMixedFramesHeader) rec.mixed = true;
  else
    throw InputError(csv_path.string() + ": line 1: expected header '" + kStereoFramesHeader + "' or '" +
                     kMixedFramesHeader + "', got '" + h + "'");
  std::int64_t last_left = 0, last_right = 0;
  std::size_t last_line = 0;
  for (size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    const std::string where = csv_path.string() + ": line " + std::to_string(i + 1);
    const auto f = splitCsv(lines[i]);
    const std::size_t fields = rec.mixed ? 3 : 5;
    if (f.size() != fields) {
      throw InputError(where + ": expected " + std::to_string(fields) + " fields, got " + std::to_string(f.size()));
    }
    RecordingFrame frame;
    frame.index = parseInt<long>(f[0], where, "index");
    if (frame.index < 0 || frame.index > limits::kMaxFrameIndex) {
      throw InputError(where + ": index: " + f[0] + " is not in 0.." + std::to_string(limits::kMaxFrameIndex));
    }
    if (!rec.frames.empty() && frame.index <= rec.frames.back().index) {
      const std::string previous = "line " + std::to_string(last_line + 1);
      throw InputError(where + ": index: " + f[0] +
                       (frame.index == rec.frames.back().index ? " appears twice (also " + previous + ")"
                                                               : " after " + std::to_string(rec.frames.back().index) +
                                                                     " on " + previous + " (indices increase)"));
    }
    if (!rec.mixed) {
      frame.t_left_ns = parseInt<std::int64_t>(f[1], where, "t_left_ns");
      frame.t_right_ns = parseInt<std::int64_t>(f[2], where, "t_right_ns");
      checkTime(frame.t_left_ns, &last_left, rec.frames.empty(), frame.index, where, "t_left_ns", &rec.clock_steps);
      checkTime(frame.t_right_ns, &last_right, rec.frames.empty(), frame.index, where, "t_right_ns",
                &rec.clock_steps);
      frame.left = imagePath(dir, f[3], where, "left");
      frame.right = imagePath(dir, f[4], where, "right");
    } else {
      frame.t_ns = parseInt<std::int64_t>(f[1], where, "t_ns");
      checkTime(frame.t_ns, &last_left, rec.frames.empty(), frame.index, where, "t_ns", &rec.clock_steps);
      frame.mixed = imagePath(dir, f[2], where, "mixed");
    }
    rec.frames.push_back(std::move(frame));
    last_line = i;
  }
  return rec;
}

namespace {

// Seconds as the recording's warnings print them: "2.04 s".
std::string secondsText(const nlohmann::json& v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f s", v.is_number() ? v.get<double>() : 0.0);
  return text;
}

// What session.json's capture_stats says the recording lost (spec, "Recording folder"):
// a camera lost and not back ("camera_lost"), or away and back ("camera_gap"). Keys of
// the wrong type are passed over: the file is the writer's, and this is a warning only.
void lossWarnings(const nlohmann::json& session, std::vector<Warning>* out) {
  if (!session.is_object() || !session.contains("capture_stats") || !session["capture_stats"].is_object()) return;
  const nlohmann::json& stats = session["capture_stats"];
  if (!stats.contains("gaps") || !stats["gaps"].is_array()) return;
  auto text = [](const nlohmann::json& g, const char* key) {
    return g.contains(key) && g[key].is_string() ? g[key].get<std::string>() : std::string("?");
  };
  auto count = [](const nlohmann::json& g, const char* key) {
    return g.contains(key) && g[key].is_number_integer() ? std::to_string(g[key].get<long>()) : std::string("?");
  };
  for (const nlohmann::json& g : stats["gaps"]) {
    if (!g.is_object()) continue;
    const bool back = g.contains("back_at") && g["back_at"].is_string();
    std::string m = "the " + text(g, "camera") + " was lost " + secondsText(g.value("lost_after_s", nlohmann::json())) +
                    " into the recording (" + text(g, "lost_at") + ")";
    if (!back) {
      m += " and did not come back: " + count(g, "pairs_before") +
           " pairs before it, none after; the recording is incomplete";
      out->push_back({"camera_lost", m, std::nullopt});
    } else {
      m += " and came back: no pairs for " + secondsText(g.value("duration_s", nlohmann::json())) + " (" +
           count(g, "pairs_missed") + " pairs missed)";
      out->push_back({"camera_gap", m, std::nullopt});
    }
  }
}

}  // namespace

std::vector<Warning> recordingWarnings(const Recording& recording) {
  std::vector<Warning> out;
  lossWarnings(recording.session, &out);
  for (const ClockStep& s : recording.clock_steps) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "%s went back %.3f s (from %lld to %lld ns): the clock was set back or a camera's clock "
                  "restarted while recording; times across the step are not comparable (the frames stay in "
                  "their recorded order)",
                  s.column.c_str(), -s.seconds(), static_cast<long long>(s.from_ns), static_cast<long long>(s.to_ns));
    out.push_back({"clock_step", text, s.index});
  }
  out.insert(out.end(), recording.read_warnings.begin(), recording.read_warnings.end());
  return out;
}

namespace {

// Copies one camera's image of row `row` into `out/folder/NNNNNN.png`, held to the
// camera's one size. Returns the path relative to `out`.
std::string copyFrameImage(const std::filesystem::path& from, const std::filesystem::path& out,
                           const char* folder, std::size_t row, OneSizeCheck* size) {
  char name[40];
  std::snprintf(name, sizeof name, "%s/%06zu.png", folder, row);
  size->check(copyImageAsPng(from, out / name), from);
  return name;
}

}  // namespace

void copyRecording(const Recording& recording, const std::filesystem::path& out, const nlohmann::json& session) {
  namespace fs = std::filesystem;
  OneSizeCheck size[2];
  std::string csv = std::string(recording.mixed ? kMixedFramesHeader : kStereoFramesHeader) + "\n";
  for (const char* sub : recording.mixed ? std::vector<const char*>{"mixed"} : std::vector<const char*>{"left", "right"}) {
    std::error_code ec;
    fs::create_directories(out / sub, ec);
    if (ec) throw InputError((out / sub).string() + ": cannot create folder: " + ec.message());
  }
  for (std::size_t i = 0; i < recording.frames.size(); ++i) {
    const RecordingFrame& f = recording.frames[i];
    if (recording.mixed) {
      const std::string m = copyFrameImage(f.mixed, out, "mixed", i, &size[0]);
      csv += std::to_string(f.index) + "," + std::to_string(f.t_ns) + "," + m + "\n";
    } else {
      const std::string l = copyFrameImage(f.left, out, "left", i, &size[0]);
      const std::string r = copyFrameImage(f.right, out, "right", i, &size[1]);
      csv += std::to_string(f.index) + "," + std::to_string(f.t_left_ns) + "," + std::to_string(f.t_right_ns) + "," +
             l + "," + r + "\n";
    }
  }
  // The rows last, as a recording is written: a folder cut off holds no row without images.
  writeFileAtomic(out / "session.json", session.dump(2) + "\n");
  writeFileAtomic(out / "frames.csv", csv);
}

std::optional<Rig> recordingRig(const Recording& recording) {
  const nlohmann::json& s = recording.session;
  if (!s.is_object() || !s.contains("rig")) return std::nullopt;
  try {
    Rig rig = rigFromJson(s["rig"], recording.dir);
    resolveMaskPaths(rig, recording.dir);
    return rig;
  } catch (const InputError& e) {
    throw InputError((recording.dir / "session.json").string() + ": rig." + e.what());
  }
}

bool recordingSwapFields(const Recording& recording) {
  const nlohmann::json& s = recording.session;
  if (!s.is_object() || !s.contains("swap_fields")) return false;
  if (!s["swap_fields"].is_boolean())
    throw InputError((recording.dir / "session.json").string() + ": \"swap_fields\" must be true or false");
  return s["swap_fields"].get<bool>();
}

std::string FrameRange::text() const {
  return (begin ? std::to_string(*begin) : std::string()) + ":" + (end ? std::to_string(*end) : std::string());
}

FrameRange parseFrameRange(const std::string& text, const std::string& option) {
  const std::string what = option + " " + text + ": ";
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos || text.find(':', colon + 1) != std::string::npos) {
    throw InputError(what + "expected A:B (frames.csv indices, B not included; either may be left out)");
  }
  auto index = [&](const std::string& part, const char* name) -> std::optional<long> {
    if (part.empty()) return std::nullopt;
    long v = 0;
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), v);
    if (ec != std::errc() || end != part.data() + part.size() || part[0] == '-' || part[0] == '+' || v < 0 ||
        v > limits::kMaxFrameIndex) {
      throw InputError(what + name + " must be a whole number from 0 to " + std::to_string(limits::kMaxFrameIndex));
    }
    return v;
  };
  FrameRange r{index(text.substr(0, colon), "A"), index(text.substr(colon + 1), "B")};
  if (r.begin && r.end && *r.end <= *r.begin) throw InputError(what + "B must be after A (B is not included)");
  return r;
}

void selectFrames(Recording* recording, const FrameRange& range, const std::string& option) {
  std::vector<RecordingFrame>& frames = recording->frames;
  if (frames.empty()) return;  // the callers name an empty recording themselves
  const long first = frames.front().index, last = frames.back().index;
  std::vector<RecordingFrame> kept;
  for (RecordingFrame& f : frames)
    if (range.contains(f.index)) kept.push_back(std::move(f));
  if (kept.empty()) {
    throw InputError(option + " " + range.text() + ": " + (recording->dir / "frames.csv").string() +
                     " has no frame in it (its frames are " + std::to_string(first) + " to " + std::to_string(last) +
                     ")");
  }
  frames = std::move(kept);
}

}  // namespace fslab
