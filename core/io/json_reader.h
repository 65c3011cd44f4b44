// Strict JSON reading with key paths in every message. Readers of fslab files walk a
// document with JsonReader so that every error says where it is:
//   "cameras[1].model.fx: must be > 0", "landmarks[0]: unknown key 'positon'".
//
// Key paths: object members are joined with '.', array elements are "[i]", the document
// itself is "" (shown as "top level"). Readers throw InputError("<keypath>: <problem>");
// the file-level functions (readRig, ...) prefix the file's path.
//
// Numbers: every number must be finite (nlohmann::json built in code may hold NaN or
// inf; text JSON cannot, and a literal that overflows a double, 1e999, is rejected by
// parseJsonFile). An integer key accepts a JSON integer or a number with an integral
// value (1536.0), because many writers emit every number as a double.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <span>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/util/error.h"

namespace fslab {

// Parses a whole file as JSON; InputError "<path>: not valid JSON: <what> at line L,
// column C" for truncated or malformed text (and for a key repeated within one object,
// which nlohmann would otherwise resolve silently to the last value), "<path>: cannot
// open" for a missing file. A file larger than limits::kMaxTextFileBytes and nesting
// deeper than limits::kMaxJsonDepth are refused before they are read or built.
nlohmann::json parseJsonFile(const std::filesystem::path& path);

// Same for text in memory; `name` stands for the file in messages.
nlohmann::json parseJsonText(const std::string& text, const std::string& name);

// Pretty JSON as the project writes it: two-space indentation, objects one member per
// line, arrays of scalars on one line ([w, x, y, z]); numbers as nlohmann writes them
// (doubles in the shortest form that reads back exactly). Ends with a newline.
std::string dumpJsonPretty(const nlohmann::ordered_json& j);

// Appends a member / an index to a key path: joinKey("cameras[1]", "fx") =
// "cameras[1].fx", joinKey("", "format") = "format", joinIndex("cameras", 1) = "cameras[1]".
std::string joinKey(const std::string& path, std::string_view key);
std::string joinIndex(const std::string& path, std::size_t index);

// Rethrows an InputError from a nested check with `prefix` ("cameras[1].model.") in front.
// Use: try { model.validate(); } catch (const InputError& e) { rethrowWithPrefix(e, ...); }
[[noreturn]] void rethrowWithPrefix(const std::exception& e, const std::string& prefix);

// Parses a JSON file and converts it with `from_json`; InputErrors get the file's path
// as prefix ("rig.json: cameras[1].model.fx: must be > 0"). Every file reader uses it.
template <typename F>
auto readJsonFileAs(const std::filesystem::path& path, F&& from_json) {
  const nlohmann::json j = parseJsonFile(path);
  try {
    return from_json(j);
  } catch (const InputError& e) {
    rethrowWithPrefix(e, path.string() + ": ");
  }
}

// A view of one JSON value with its key path. Cheap to copy (holds a pointer).
class JsonReader {
 public:
  explicit JsonReader(const nlohmann::json& value, std::string path = {});

  const nlohmann::json& value() const { return *value_; }
  const std::string& path() const { return path_; }

  // Throws InputError("<path>: <problem>"); for the document itself "top level: ...".
  [[noreturn]] void fail(const std::string& problem) const;

  // --- checks on this value ---
  const JsonReader& expectObject() const;
  const JsonReader& expectArray() const;
  // Unknown keys are errors: "<path>: unknown key 'positon' (allowed: id, position, ...)".
  const JsonReader& allowKeys(std::initializer_list<std::string_view> keys) const;
  const JsonReader& allowKeys(std::span<const std::string_view> keys) const;
  double asNumber() const;     // finite
  int asInt() const;           // integral value within int
  std::string asString() const;
  bool asBool() const;
  std::vector<double> asNumbers(std::optional<std::size_t> n = std::nullopt) const;

  // --- members of an object ---
  bool has(std::string_view key) const;  // present (a null value counts as present)
  JsonReader member(std::string_view key) const;  // "<path>.<key>: missing" if absent
  std::optional<JsonReader> optionalMember(std::string_view key) const;
  std::vector<std::string> keys() const;  // sorted (nlohmann::json keeps objects sorted)

  double number(std::string_view key) const { return member(key).asNumber(); }
  int integer(std::string_view key) const { return member(key).asInt(); }
  std::string string(std::string_view key) const { return member(key).asString(); }
  bool boolean(std::string_view key) const { return member(key).asBool(); }
  std::vector<double> numbers(std::string_view key,
                              std::optional<std::size_t> n = std::nullopt) const {
    return member(key).asNumbers(n);
  }
  template <int N>
  Eigen::Matrix<double, N, 1> vector(std::string_view key) const {
    const std::vector<double> v = numbers(key, N);
    return Eigen::Map<const Eigen::Matrix<double, N, 1>>(v.data());
  }

  // The free-form `extra` object, or null when absent; "<path>.extra: must be an object".
  nlohmann::json extra() const;

  // --- elements of an array ---
  std::size_t size() const;
  JsonReader operator[](std::size_t i) const;

  // Name of a JSON value's type for messages: "string", "array", ...
  static std::string typeName(const nlohmann::json& value);

 private:
  const nlohmann::json* value_;
  std::string path_;
};

}  // namespace fslab
