// Reading diffusers config.json files: optional keys keep the class defaults (as diffusers does).
#pragma once

#include <nlohmann/json.hpp>

namespace aniclipart::models::detail {

/// Sets `out` from j[key] when the key is present and not null; leaves the default otherwise.
template <typename T>
void read_if_present(const nlohmann::json& j, const char* key, T& out) {
  if (j.contains(key) && !j.at(key).is_null()) out = j.at(key).get<T>();
}

}  // namespace aniclipart::models::detail
