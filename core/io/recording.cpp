#include "core/io/recording.h"

#include <charconv>
#include <sstream>
#include <string>

#include "core/io/json_reader.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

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

}  // namespace

Recording readRecording(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw InputError(dir.string() + ": not a recording folder");
  Recording rec;
  rec.dir = dir;
  const fs::path session = dir / "session.json";
  if (fs::exists(session)) rec.session = parseJsonFile(session);
  const fs::path csv_path = dir / "frames.csv";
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
  if (h == "index,t_left_ns,t_right_ns,left,right") rec.mixed = false;
  else if (h == "index,t_ns,mixed") rec.mixed = true;
  else
    throw InputError(csv_path.string() + ": line 1: expected header 'index,t_left_ns,t_right_ns,left,right' or "
                     "'index,t_ns,mixed', got '" + h + "'");
  for (size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    const std::string where = csv_path.string() + ": line " + std::to_string(i + 1);
    const auto f = splitCsv(lines[i]);
    RecordingFrame frame;
    if (!rec.mixed) {
      if (f.size() != 5) throw InputError(where + ": expected 5 fields, got " + std::to_string(f.size()));
      frame.index = parseInt<long>(f[0], where, "index");
      frame.t_left_ns = parseInt<std::int64_t>(f[1], where, "t_left_ns");
      frame.t_right_ns = parseInt<std::int64_t>(f[2], where, "t_right_ns");
      frame.left = dir / f[3];
      frame.right = dir / f[4];
    } else {
      if (f.size() != 3) throw InputError(where + ": expected 3 fields, got " + std::to_string(f.size()));
      frame.index = parseInt<long>(f[0], where, "index");
      frame.t_ns = parseInt<std::int64_t>(f[1], where, "t_ns");
      frame.mixed = dir / f[2];
    }
    rec.frames.push_back(std::move(frame));
  }
  return rec;
}

bool recordingSwapFields(const Recording& recording) {
  const nlohmann::json& s = recording.session;
  if (!s.is_object() || !s.contains("swap_fields")) return false;
  if (!s["swap_fields"].is_boolean())
    throw InputError((recording.dir / "session.json").string() + ": \"swap_fields\" must be true or false");
  return s["swap_fields"].get<bool>();
}

}  // namespace fslab
