#pragma once
// Reads a scene file (docs/scene-format.md) into engine::Scene. Every field is checked
// here, once; errors name the file and the JSON path.
#include <nlohmann/json.hpp>
#include <string>

#include "engine/scene.h"

namespace shearlab::cli {

engine::Scene scene_from_json(const nlohmann::json& j, const std::string& source, const std::string& base_dir);

}  // namespace shearlab::cli
