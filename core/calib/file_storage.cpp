#include "core/calib/file_storage.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <optional>
#include <sstream>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include "core/util/atomic_file.h"
#include "core/util/file_checks.h"
#include "core/util/limits.h"

namespace fslab {

namespace {

bool isDigit(char c) { return c >= '0' && c <= '9'; }
bool isAlnum(char c) { return isDigit(c) || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }

// OpenCV's YAML parser (persistence_yml.cpp, parseValue) takes a plain scalar for a number
// when it starts as one: a digit; + or - then a digit or '.'; '.' then a letter or digit.
bool startsAsNumber(const std::string& s) {
  const char c = s.empty() ? '\0' : s[0], d = s.size() > 1 ? s[1] : '\0';
  return isDigit(c) || ((c == '-' || c == '+') && (isDigit(d) || d == '.')) || (c == '.' && isAlnum(d));
}

// The JSON text of the number OpenCV's parsers read from all of `s`, or nullopt when `s`
// is not one number. After a sign and digits, '.', 'e' or 'E' makes it a real (strtod, or
// OpenCV's .Inf and .NaN), else an integer (strtoll, base 0: 0x1f and 017 too); both pass
// as written, except integers beyond 32 bits, which FileStorage would wrap without a word
// (10000000000 reads as 1410065408): they pass as the real of the same value.
// from_chars is strtod without the locale.
std::optional<std::string> numberText(const std::string& s) {
  const size_t sign = s[0] == '+' || s[0] == '-';
  size_t i = sign;
  while (i < s.size() && isDigit(s[i])) ++i;
  if (i < s.size() && (s[i] == '.' || s[i] == 'e' || s[i] == 'E')) {
    const std::string body = s.substr(sign);
    for (const char* special : {".Inf", ".inf", ".INF", ".NaN", ".nan", ".NAN"}) {
      if (body == special) return s;
    }
    double value;
    const auto [end, ec] = std::from_chars(s.data() + sign, s.data() + s.size(), value);
    if (end != s.data() + s.size() || ec == std::errc::invalid_argument) return std::nullopt;
    return s;
  }
  errno = 0;
  char* end = nullptr;
  const long long value = std::strtoll(s.c_str(), &end, 0);
  if (end != s.c_str() + s.size() || errno == ERANGE) return std::nullopt;
  if (value >= std::numeric_limits<int>::min() && value <= std::numeric_limits<int>::max()) return s;
  return std::to_string(value) + ".0";
}

std::string jsonString(const std::string& s, const YAML::Mark& mark);

struct YamlFailure {
  YAML::Mark mark;
  std::string message;
};

// yaml-cpp's events written out as FileStorage's JSON form, one value or key a line (the
// JSON parser reads line by line). Keeps the first document; later ones are checked only.
class JsonFromYaml final : public YAML::EventHandler {
 public:
  std::string json;
  bool keep = true;

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override { keep = false; }
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override {
    if (!levels_.empty() && levels_.back().map && levels_.back().expect_key) throw YamlFailure{mark, "an empty key"};
    value(mark, false, "null");
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    throw YamlFailure{mark, "an alias (*name): OpenCV's YAML has none"};
  }
  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t, const std::string& text) override {
    if (!levels_.empty() && levels_.back().map && levels_.back().expect_key) {
      if (text.empty()) throw YamlFailure{mark, "an empty key"};
      Level& map = levels_.back();
      write(map.count++ ? ",\n" : "");
      write(jsonString(text, mark) + ":\n");
      map.expect_key = false;
      return;
    }
    const bool forced_number = tag == "tag:yaml.org,2002:int" || tag == "tag:yaml.org,2002:float";
    const bool string = tag == "!" || tag == "tag:yaml.org,2002:str";
    const std::optional<std::string> number =
        !string && !text.empty() && (forced_number || startsAsNumber(text)) ? numberText(text) : std::nullopt;
    if (number) {
      value(mark, false, *number);  // FileStorage converts the same characters as from YAML
    } else if (forced_number) {
      throw YamlFailure{mark, "'" + text + "' is not a number"};
    } else {
      value(mark, false, jsonString(text, mark));
    }
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    if (levels_.empty()) throw YamlFailure{mark, "the top level is a sequence, not a map"};
    value(mark, true, "[\n");
    levels_.push_back({false});
  }
  void OnSequenceEnd() override { close("\n]"); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    value(mark, true, "{\n");
    levels_.push_back({true});
  }
  void OnMapEnd() override { close("\n}"); }

 private:
  struct Level {
    bool map;
    bool expect_key = true;
    int count = 0;
  };
  std::vector<Level> levels_;

  void write(const std::string& s) {
    if (keep) json += s;
  }
  // A value (a scalar, or the opening of a collection) where the structure allows one.
  void value(const YAML::Mark& mark, bool collection, const std::string& text) {
    if (levels_.empty()) {
      if (!collection) throw YamlFailure{mark, "the top level is not a map"};
    } else {
      Level& parent = levels_.back();
      if (parent.map && parent.expect_key) throw YamlFailure{mark, "a key that is not a text (complex keys are not supported)"};
      if (parent.map) {
        parent.expect_key = true;
      } else {
        write(parent.count++ ? ",\n" : "");
      }
      if (collection && static_cast<int>(levels_.size()) >= limits::kMaxJsonDepth) {
        throw YamlFailure{mark, "nested deeper than " + std::to_string(limits::kMaxJsonDepth) + " levels"};
      }
    }
    write(text);
  }
  void close(const std::string& text) {
    levels_.pop_back();
    write(text);
  }
};

// A JSON string as FileStorage 4.6 reads it: it knows \" \\ \n \r \t, not \u.
std::string jsonString(const std::string& s, const YAML::Mark& mark) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (static_cast<unsigned char>(c) < 0x20) {
      throw YamlFailure{mark, "a control character (byte " + std::to_string(static_cast<int>(c)) + ") in a text"};
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace

std::string yamlAsFileStorageJson(const std::string& text, const std::string& where) {
  const std::string bom = "\xEF\xBB\xBF";
  std::string yaml = text.rfind(bom, 0) == 0 ? text.substr(bom.size()) : text;
  // OpenCV's first line, `%YAML:1.0`, is not YAML's directive syntax: checked as OpenCV
  // checks it, then blanked (the line stays, so yaml-cpp's line numbers are the file's).
  if (yaml.rfind("%YAML", 0) == 0) {
    if (yaml.rfind("%YAML:1.", 0) != 0 && yaml.rfind("%YAML 1.", 0) != 0) {
      throw InputError(where + ": cannot be parsed: line 1: unsupported YAML version (OpenCV reads 1.x)");
    }
    yaml.erase(0, std::min(yaml.find('\n'), yaml.size()));
  }
  std::istringstream in(yaml);
  JsonFromYaml events;
  try {
    YAML::Parser parser(in);
    if (!parser.HandleNextDocument(events)) throw YamlFailure{YAML::Mark::null_mark(), "no YAML document"};
    while (parser.HandleNextDocument(events)) {
    }
  } catch (const YamlFailure& e) {
    const std::string at = e.mark.is_null() ? "" : "line " + std::to_string(e.mark.line + 1) + ", column " +
                                                       std::to_string(e.mark.column + 1) + ": ";
    throw InputError(where + ": cannot be parsed: " + at + e.message);
  } catch (const YAML::Exception& e) {
    throw InputError(where + ": cannot be parsed: line " + std::to_string(e.mark.line + 1) + ", column " +
                     std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (events.json.empty()) throw InputError(where + ": cannot be parsed: the top level is not a map");
  return events.json;
}

cv::FileStorage openStorage(const std::filesystem::path& path, StorageSyntax syntax) {
  requireRegularFile(path);
  limits::checkFileSize(path, limits::kMaxTextFileBytes);
  const std::string text = readFile(path);
  // OpenCV 4.6's XML parser dereferences NULL on a header mangled with NUL bytes; no YAML,
  // XML or JSON text holds one, so such a file never reaches FileStorage.
  if (const size_t at = text.find('\0'); at != std::string::npos) {
    throw InputError(path.string() + ": holds a NUL byte (byte " + std::to_string(at) +
                     "): not a YAML, XML or JSON text file");
  }
  // FileStorage tells the syntax by the first bytes after a byte order mark.
  const size_t start = text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;
  const bool yaml = syntax == StorageSyntax::kYaml || text.compare(start, 5, "%YAML") == 0;
  return readStorage(path, [&] {
    cv::FileStorage f;
    if (yaml) {
      f.open(yamlAsFileStorageJson(text, path.string()),
             cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_JSON);
    } else {
      f.open(path.string(), cv::FileStorage::READ);
    }
    if (!f.isOpened()) throw InputError(path.string() + ": cannot be parsed");
    return f;
  });
}

std::vector<double> matrixValues(const cv::FileNode& node, const std::string& what) {
  const cv::FileNode rows = node["rows"], cols = node["cols"], dt = node["dt"], data = node["data"];
  if (!rows.isInt() || !cols.isInt()) {
    throw InputError(what + ": an opencv-matrix needs rows and cols, whole numbers");
  }
  if (!dt.isString()) throw InputError(what + ": an opencv-matrix needs dt, its element type");
  const std::string type = dt;
  // dt is a count of channels (1 when absent) and a type letter, e.g. "d" or "2d".
  const size_t letters = type.find_first_not_of("0123456789");
  const int channels = letters == 0 || letters == std::string::npos ? 1 : std::atoi(type.substr(0, std::min<size_t>(letters, 4)).c_str());
  const std::int64_t r = static_cast<int>(rows), c = static_cast<int>(cols);
  if (r < 0 || c < 0 || channels < 1 || channels > CV_CN_MAX) {
    throw InputError(what + ": opencv-matrix of " + std::to_string(r) + " x " + std::to_string(c) + " x " +
                     std::to_string(channels) + " (dt '" + type + "'): rows, cols must be >= 0, channels 1.." +
                     std::to_string(CV_CN_MAX));
  }
  const std::int64_t count = r * c * channels;
  if (count > limits::kMaxMatrixValues) {
    throw InputError(what + ": opencv-matrix of " + std::to_string(r) + " x " + std::to_string(c) + " x " +
                     std::to_string(channels) + " = " + std::to_string(count) + " values, more than the limit of " +
                     std::to_string(limits::kMaxMatrixValues));
  }
  const std::int64_t given = data.isSeq() ? static_cast<std::int64_t>(data.size())
                             : (data.isInt() || data.isReal()) ? 1 : 0;
  if (given != count) {
    throw InputError(what + ": opencv-matrix of " + std::to_string(r) + " x " + std::to_string(c) + " x " +
                     std::to_string(channels) + " needs " + std::to_string(count) + " data, has " +
                     std::to_string(given));
  }
  if (count == 0) return {};
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception& e) {
    throw InputError(what + ": " + e.msg);
  }
  m.convertTo(m, CV_64F);
  m = m.reshape(1, 1).clone();
  return std::vector<double>(m.begin<double>(), m.end<double>());
}

}  // namespace fslab
