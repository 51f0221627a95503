// rig.json: the rig as a JSON document (docs/rig-format.md).
#pragma once

#include <string>

#include "aniclipart/rig/rig.h"

namespace aniclipart::rig {

/// Serializes the rig (format "aniclipart-rig", version 1). `normalized_svg` (may be empty) is stored
/// as the "scene_svg" string.
std::string rig_to_json(const Rig& rig, const std::string& normalized_svg = "");

/// Parses rig.json back. Throws input_error(file, …) for malformed documents.
Rig rig_from_json(const std::string& text, const std::string& file = "");

/// Writes rig.json atomically.
void write_rig_json(const std::string& path, const Rig& rig, const std::string& normalized_svg = "");

}  // namespace aniclipart::rig
