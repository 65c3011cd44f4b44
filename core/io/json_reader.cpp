#include "core/io/json_reader.h"

#include <climits>
#include <functional>
#include <cmath>
#include <set>
#include <sstream>

#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/limits.h"

namespace fslab {
namespace {

using nlohmann::json;

// Tracks the key path during parsing so that a key repeated within one object is an
// error naming its path, and refuses nesting deeper than limits::kMaxJsonDepth before
// the deeper levels exist (a tree 100 000 levels deep overflows the stack when copied).
// nlohmann's parser callback reports containers and keys, not positions, so these
// messages have a key path instead of a line.
class DuplicateKeyCheck {
 public:
  explicit DuplicateKeyCheck(const std::string& name) : name_(name) {}

  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    using E = json::parse_event_t;
    switch (event) {
      case E::object_start:
      case E::array_start:
        stack_.push_back(Level{event == E::array_start, 0, {}, {}});
        if (stack_.size() > static_cast<std::size_t>(limits::kMaxJsonDepth)) tooDeep();
        break;
      case E::key: onKey(parsed.get<std::string>()); break;  // `parsed` is the key
      case E::object_end:
      case E::array_end:
        stack_.pop_back();
        elementDone();
        break;
      case E::value: elementDone(); break;
    }
    return true;
  }

 private:
  struct Level {
    bool is_array;
    std::size_t index;
    std::string key;
    std::set<std::string> seen;
  };

  void onKey(const std::string& key) {
    Level& top = stack_.back();
    top.key = key;
    if (!top.seen.insert(top.key).second) {
      throw InputError(name_ + ": " + path() + ": key appears twice in one object");
    }
  }
  [[noreturn]] void tooDeep() const {
    std::string at = path();
    if (at.size() > 60) at = at.substr(0, 60) + "...";
    throw InputError(name_ + ": objects and arrays nested more than " +
                     std::to_string(limits::kMaxJsonDepth) + " levels deep (the limit), at " + at);
  }
  void elementDone() {
    if (!stack_.empty() && stack_.back().is_array) ++stack_.back().index;
  }
  std::string path() const {
    std::string p;
    for (const Level& level : stack_) {
      p = level.is_array ? joinIndex(p, level.index) : joinKey(p, level.key);
    }
    return p;
  }

  std::string name_;
  std::vector<Level> stack_;
};

// "line L, column C" of a byte offset (0-based) in `text`.
std::string lineColumn(const std::string& text, std::size_t offset) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// nlohmann's what() starts with "[json.exception.<kind>.<id>] ".
std::string stripExceptionId(const std::string& what) {
  const std::size_t close = what.find("] ");
  return close == std::string::npos ? what : what.substr(close + 2);
}

std::string indent(int n) { return std::string(static_cast<std::size_t>(n), ' '); }

void dumpPretty(const nlohmann::ordered_json& j, int level, std::string* out) {
  if (j.is_object()) {
    if (j.empty()) {
      *out += "{}";
      return;
    }
    *out += "{\n";
    std::size_t i = 0;
    for (const auto& [key, value] : j.items()) {
      *out += indent(level + 2) + nlohmann::ordered_json(key).dump() + ": ";
      dumpPretty(value, level + 2, out);
      *out += ++i < j.size() ? ",\n" : "\n";
    }
    *out += indent(level) + "}";
  } else if (j.is_array()) {
    bool scalars = true;
    for (const auto& e : j) scalars = scalars && !e.is_structured();
    if (j.empty() || scalars) {
      *out += "[";
      for (std::size_t i = 0; i < j.size(); ++i) *out += (i ? ", " : "") + j[i].dump();
      *out += "]";
      return;
    }
    *out += "[\n";
    for (std::size_t i = 0; i < j.size(); ++i) {
      *out += indent(level + 2);
      dumpPretty(j[i], level + 2, out);
      *out += i + 1 < j.size() ? ",\n" : "\n";
    }
    *out += indent(level) + "]";
  } else {
    *out += j.dump();
  }
}

}  // namespace

json parseJsonText(const std::string& text, const std::string& name) {
  DuplicateKeyCheck check(name);
  try {
    return json::parse(text, std::ref(check));
  } catch (const json::parse_error& e) {
    // "parse error at line L, column C: <what>" -> "<what> at line L, column C"
    std::string what = stripExceptionId(e.what());
    const std::size_t at = what.find(" at line ");
    const std::size_t colon = what.find(": ", at == std::string::npos ? 0 : at);
    if (at != std::string::npos && colon != std::string::npos) {
      what = what.substr(colon + 2) + what.substr(at, colon - at);
    } else {
      what += " at " + lineColumn(text, e.byte > 0 ? e.byte - 1 : 0);
    }
    throw InputError(name + ": not valid JSON: " + what);
  } catch (const json::out_of_range& e) {
    // A number literal outside double's range ("number overflow parsing '1e999'"): no
    // position from nlohmann, so find the literal in the text.
    std::string what = stripExceptionId(e.what());
    const std::size_t q0 = what.find('\''), q1 = what.rfind('\'');
    if (q0 != std::string::npos && q1 > q0) {
      const std::size_t pos = text.find(what.substr(q0 + 1, q1 - q0 - 1));
      if (pos != std::string::npos) what += " at " + lineColumn(text, pos);
    }
    throw InputError(name + ": not valid JSON: " + what);
  }
}

json parseJsonFile(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw InputError(path.string() + ": cannot open: no such file");
  limits::checkFileSize(path, limits::kMaxTextFileBytes);
  return parseJsonText(readFile(path), path.string());
}

std::string dumpJsonPretty(const nlohmann::ordered_json& j) {
  std::string out;
  dumpPretty(j, 0, &out);
  out += "\n";
  return out;
}

std::string joinKey(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string joinIndex(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

void rethrowWithPrefix(const std::exception& e, const std::string& prefix) {
  throw InputError(prefix + e.what());
}

JsonReader::JsonReader(const json& value, std::string path)
    : value_(&value), path_(std::move(path)) {}

void JsonReader::fail(const std::string& problem) const {
  throw InputError((path_.empty() ? std::string("top level") : path_) + ": " + problem);
}

std::string JsonReader::typeName(const json& value) {
  if (value.is_number_float() && !std::isfinite(value.get<double>())) {
    std::ostringstream s;
    s << value.get<double>();
    return s.str();  // "nan", "inf"
  }
  return value.type_name();
}

const JsonReader& JsonReader::expectObject() const {
  if (!value_->is_object()) fail("must be an object, got " + typeName(*value_));
  return *this;
}

const JsonReader& JsonReader::expectArray() const {
  if (!value_->is_array()) fail("must be an array, got " + typeName(*value_));
  return *this;
}

const JsonReader& JsonReader::allowKeys(std::initializer_list<std::string_view> keys) const {
  return allowKeys(std::span<const std::string_view>(keys.begin(), keys.size()));
}

const JsonReader& JsonReader::allowKeys(std::span<const std::string_view> keys) const {
  expectObject();
  for (const auto& item : value_->items()) {
    bool known = false;
    for (std::string_view k : keys) known = known || item.key() == k;
    if (known) continue;
    std::string allowed;
    for (std::string_view k : keys) allowed += (allowed.empty() ? "" : ", ") + std::string(k);
    fail("unknown key '" + item.key() + "' (allowed: " + allowed + ")");
  }
  return *this;
}

double JsonReader::asNumber() const {
  if (!value_->is_number()) fail("must be a number, got " + typeName(*value_));
  const double v = value_->get<double>();
  if (!std::isfinite(v)) fail("must be a finite number, got " + typeName(*value_));
  return v;
}

int JsonReader::asInt() const {
  if (value_->is_number_integer()) {  // signed or unsigned
    const bool fits = value_->is_number_unsigned()
                          ? value_->get<std::uint64_t>() <= static_cast<std::uint64_t>(INT_MAX)
                          : value_->get<std::int64_t>() >= INT_MIN &&
                                value_->get<std::int64_t>() <= INT_MAX;
    if (!fits) fail("must be an integer within +-" + std::to_string(INT_MAX) + ", got " + value_->dump());
    return static_cast<int>(value_->get<std::int64_t>());
  }
  const double v = asNumber();
  if (v != std::floor(v) || v < INT_MIN || v > INT_MAX) {
    fail("must be an integer, got " + value_->dump());
  }
  return static_cast<int>(v);
}

std::string JsonReader::asString() const {
  if (!value_->is_string()) fail("must be a string, got " + typeName(*value_));
  return value_->get<std::string>();
}

bool JsonReader::asBool() const {
  if (!value_->is_boolean()) fail("must be true or false, got " + typeName(*value_));
  return value_->get<bool>();
}

std::vector<double> JsonReader::asNumbers(std::optional<std::size_t> n) const {
  if (!value_->is_array() || (n && value_->size() != *n)) {
    const std::string what = n ? "an array of " + std::to_string(*n) + " numbers"
                               : std::string("an array of numbers");
    fail("must be " + what + ", got " +
         (value_->is_array() ? std::to_string(value_->size()) + " values" : typeName(*value_)));
  }
  std::vector<double> out(value_->size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = (*this)[i].asNumber();
  return out;
}

bool JsonReader::has(std::string_view key) const {
  expectObject();
  return value_->contains(key);
}

JsonReader JsonReader::member(std::string_view key) const {
  expectObject();
  const auto it = value_->find(key);
  if (it == value_->end()) throw InputError(joinKey(path_, key) + ": missing");
  return JsonReader(*it, joinKey(path_, key));
}

std::optional<JsonReader> JsonReader::optionalMember(std::string_view key) const {
  if (!has(key)) return std::nullopt;
  return member(key);
}

std::vector<std::string> JsonReader::keys() const {
  expectObject();
  std::vector<std::string> out;
  for (const auto& item : value_->items()) out.push_back(item.key());
  return out;
}

json JsonReader::extra() const {
  const auto e = optionalMember("extra");
  if (!e) return nullptr;
  e->expectObject();
  return e->value();
}

std::size_t JsonReader::size() const {
  expectArray();
  return value_->size();
}

JsonReader JsonReader::operator[](std::size_t i) const {
  expectArray();
  return JsonReader(value_->at(i), joinIndex(path_, i));
}

}  // namespace fslab
