#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace stribeck {
// Writes through a temporary file and a rename, so a crash never leaves a half-written summary.
void write_json_file(const std::string& path, const nlohmann::json& value);
}  // namespace stribeck
