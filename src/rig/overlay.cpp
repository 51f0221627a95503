// Rig overlay picture: clipart, meshes, bones, numbered keypoints (digits from a built-in font) and
// their names (OpenCV's Hershey font) when the rig has any.
#include "aniclipart/rig/overlay.h"


#include <cmath>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "aniclipart/core/error.h"
#include "aniclipart/raster/render_rgba.h"

namespace aniclipart::rig {

namespace {

// 3×5 digits, one row per byte (bit 2 = left column).
constexpr uint8_t kDigits[10][5] = {
    {7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1},
    {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7},
};

void draw_number(cv::Mat& img, int value, int x, int y, int cell, const cv::Scalar& ink, const cv::Scalar& halo) {
  const std::string s = std::to_string(value);
  const int w = static_cast<int>(s.size()) * 4 * cell - cell;
  cv::rectangle(img, cv::Rect(x - cell, y - cell, w + 2 * cell, 7 * cell), halo, cv::FILLED);
  for (size_t k = 0; k < s.size(); ++k) {
    const auto& g = kDigits[s[k] - '0'];
    for (int r = 0; r < 5; ++r)
      for (int c = 0; c < 3; ++c)
        if (g[r] & (4 >> c))
          cv::rectangle(img, cv::Rect(x + static_cast<int>(k) * 4 * cell + c * cell, y + r * cell, cell, cell), ink,
                        cv::FILLED);
  }
}

}  // namespace

imageio::ImageRgba8 render_rig_overlay(const svg::Scene& scene, const Rig& rig, double scale) {
  ANICLIPART_CHECK(scale > 0 && scale <= 16, "scale must be in (0, 16], got ", scale);
  const int W = std::max(1, static_cast<int>(std::lround(rig.width * scale)));
  const int H = std::max(1, static_cast<int>(std::lround(rig.height * scale)));
  raster::RenderOptions ro;
  ro.width = W;
  ro.height = H;
  ro.view = svg::Affine::scale(scale, scale);
  ro.background = {1, 1, 1, 1};
  imageio::ImageRgba8 out;
  out.width = W;
  out.height = H;
  out.pixels = raster::to_straight_rgba8(raster::render_scene_rgba(scene, ro));
  cv::Mat img(H, W, CV_8UC4, out.pixels.data());
  // Fade the clipart so the rig stands out.
  img = img * 0.55 + cv::Scalar(255, 255, 255, 255) * 0.45;
  constexpr int kShift = 3;
  auto pt = [&](svg::Vec2 p) {
    return cv::Point(static_cast<int>(std::lround(p.x * scale * 8)), static_cast<int>(std::lround(p.y * scale * 8)));
  };
  const cv::Scalar palette[] = {{40, 90, 200, 255}, {20, 150, 60, 255}, {170, 60, 170, 255},
                                {200, 120, 0, 255},  {0, 140, 160, 255}, {110, 110, 110, 255}};
  for (size_t li = 0; li < rig.layers.size(); ++li) {
    const auto& m = rig.layers[li].mesh;
    const cv::Scalar col = palette[li % 6];
    for (const auto& t : m.triangles)
      for (int k = 0; k < 3; ++k) {
        const int a = t[k], b = t[(k + 1) % 3];
        cv::line(img, pt(m.vertices[a]), pt(m.vertices[b]), col, 1, cv::LINE_AA, kShift);
      }
  }
  const int thick = std::max(2, static_cast<int>(std::lround(scale * 1.5)));
  for (const auto& b : rig.bones)
    if (b[0] >= 0 && b[1] >= 0 && b[0] < static_cast<int>(rig.keypoints.size()) &&
        b[1] < static_cast<int>(rig.keypoints.size()))
      cv::line(img, pt(rig.keypoints[b[0]]), pt(rig.keypoints[b[1]]), cv::Scalar(220, 30, 30, 255), thick, cv::LINE_AA,
               kShift);
  const int radius = std::max(3, static_cast<int>(std::lround(scale * 2.5)));
  const int cell = std::max(1, static_cast<int>(std::lround(scale)));
  for (size_t i = 0; i < rig.keypoints.size(); ++i) {
    const cv::Point c = pt(rig.keypoints[i]);
    cv::circle(img, c, radius * 8, cv::Scalar(0, 0, 0, 255), cv::FILLED, cv::LINE_AA, kShift);
    cv::circle(img, c, (radius - 1) * 8, cv::Scalar(255, 220, 0, 255), cv::FILLED, cv::LINE_AA, kShift);
    draw_number(img, static_cast<int>(i), c.x / 8 + radius + cell, c.y / 8 - radius - 4 * cell, cell,
                cv::Scalar(0, 0, 0, 255), cv::Scalar(255, 255, 255, 255));
  }
  // Names beside the numbers (Hershey vector font: white halo, then dark ink).
  if (!rig.keypoint_names.empty()) {
    const double font = 0.3 * std::max(1.0, scale * 0.75);
    for (size_t i = 0; i < rig.keypoints.size() && i < rig.keypoint_names.size(); ++i) {
      const std::string& name = rig.keypoint_names[i];
      if (name.empty()) continue;
      const cv::Point c = pt(rig.keypoints[i]);
      const cv::Point at(c.x / 8 + radius + cell, c.y / 8 + radius + 5 * cell);
      cv::putText(img, name, at, cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(255, 255, 255, 255), 3, cv::LINE_AA);
      cv::putText(img, name, at, cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(20, 20, 120, 255), 1, cv::LINE_AA);
    }
  }
  return out;
}

}  // namespace aniclipart::rig
