// Strict JSON reading with key paths in every message. Readers of fslab files walk a
// document with JsonReader so that every error says where it is:
//   "cameras[1].model.fx: must be > 0", "landmarks[0]: unknown key 'positon'".
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace fslab {

// Parses a whole file as JSON; InputError "<path>: not valid JSON: <what> (line L)" for
// truncated or malformed text, "<path>: cannot open" for a missing file.
nlohmann::json parseJsonFile(const std::filesystem::path& path);

}  // namespace fslab
