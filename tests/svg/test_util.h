// Shared helpers for the svg module's tests.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "aniclipart/svg/read_svg.h"
#include "aniclipart/svg/scene.h"

namespace aniclipart::svg::test {

/// Wraps `body` in an <svg> root of the given size (user units = pixels).
inline std::string doc(const std::string& body, const std::string& size = "width=\"100\" height=\"100\"") {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" " + size + ">" +
         body + "</svg>";
}

/// Reads an in-memory document.
inline Scene read(const std::string& text) { return read_svg_string(text, "test.svg"); }

/// The message of the aniclipart::Error that `f` throws, or "" when it throws nothing.
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_VEC_NEAR(v, ex, ey, tol) \
  do {                                  \
    EXPECT_NEAR((v).x, (ex), (tol));    \
    EXPECT_NEAR((v).y, (ey), (tol));    \
  } while (0)

#define EXPECT_VEC_EQ(v, ex, ey)    \
  do {                              \
    EXPECT_DOUBLE_EQ((v).x, (ex));  \
    EXPECT_DOUBLE_EQ((v).y, (ey));  \
  } while (0)

}  // namespace aniclipart::svg::test
