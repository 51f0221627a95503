// Exact comparison of two svg::Scene values (for tests and round-trip checks).
#pragma once

#include <string>

#include "aniclipart/svg/scene.h"

namespace aniclipart::svg {

/// True when every field of `a` equals `b` bit for bit (doubles compared with ==). When they
/// differ and `difference` is not null, it receives a description of the first difference
/// ("paths[3].contours[0].points[7].x: 1.5 vs 1.25").
bool scenes_equal(const Scene& a, const Scene& b, std::string* difference = nullptr);

}  // namespace aniclipart::svg
