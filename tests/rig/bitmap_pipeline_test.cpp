// The bitmap route against the vector route: examples/clipart/dancer.svg rigged as vectors, and a
// PNG rendered from it rigged with the SAME keypoints and bones; both posed with the same ARAP
// targets; the bitmap frames (raster::warp_texture) must match the vector frames
// (warp_layered → warp_scene → render_scene) closely.
#include <ATen/ATen.h>
#include <gtest/gtest.h>
#include <torch/csrc/autograd/autograd.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "aniclipart/deform/arap.h"
#include "aniclipart/deform/warp.h"
#include "aniclipart/deform/warp_scene.h"
#include "aniclipart/raster/render.h"
#include "aniclipart/raster/warp_texture.h"
#include "aniclipart/rig/bitmap.h"
#include "aniclipart/rig/rig.h"
#include "aniclipart/svg/normalize.h"
#include "aniclipart/svg/read_svg.h"

namespace aniclipart::rig {
namespace {

at::Tensor points_tensor(const std::vector<svg::Vec2>& pts) {
  std::vector<double> v;
  for (const auto& p : pts) v.push_back(p.x), v.push_back(p.y);
  return at::tensor(v, at::kDouble).reshape({static_cast<int64_t>(pts.size()), 2});
}

at::Tensor faces_tensor(const Mesh& m) {
  std::vector<int64_t> v;
  for (const auto& t : m.triangles) v.insert(v.end(), {t[0], t[1], t[2]});
  return at::tensor(v, at::kLong).reshape({static_cast<int64_t>(m.triangles.size()), 3});
}

// Layer-0 ARAP of a rig for keypoint targets [F, K, 2].
at::Tensor pose_layer(const RigLayer& l, const at::Tensor& targets) {
  std::vector<int64_t> hv(l.keypoint_vertices.begin(), l.keypoint_vertices.end());
  std::vector<int64_t> kp(l.keypoint_indices.begin(), l.keypoint_indices.end());
  const deform::ARAPData d =
      deform::arap_precompute(points_tensor(l.mesh.vertices), faces_tensor(l.mesh), at::tensor(hv, at::kLong));
  return deform::arap_solve(d, targets.index_select(1, at::tensor(kp, at::kLong)));
}

imageio::ImageRgba8 to_image(const at::Tensor& premultiplied) {
  const at::Tensor rgba = raster::to_straight_rgba8(premultiplied).contiguous();
  imageio::ImageRgba8 img;
  img.height = static_cast<int>(rgba.size(0));
  img.width = static_cast<int>(rgba.size(1));
  img.pixels.assign(rgba.data_ptr<uint8_t>(), rgba.data_ptr<uint8_t>() + rgba.numel());
  return img;
}

// Triangles up to 120 px² (instead of 30): ARAP's precompute is cubic in the vertex count, and the
// comparison does not need the fine mesh.
RigOptions coarse() {
  RigOptions o;
  o.max_area = 120;
  return o;
}

// Frame 0 at rest, then every keypoint swinging by up to 6 px (a smooth, non-rigid motion).
at::Tensor make_poses(const std::vector<svg::Vec2>& kp, int frames) {
  std::vector<double> v;
  for (int f = 0; f < frames; ++f)
    for (size_t k = 0; k < kp.size(); ++k) {
      const double a = f == 0 ? 0 : 6 * std::sin(0.9 * f + 0.7 * k), b = f == 0 ? 0 : 4 * std::cos(1.1 * f + 1.3 * k);
      v.push_back(kp[k].x + a), v.push_back(kp[k].y + b);
    }
  return at::tensor(v, at::kDouble).reshape({frames, static_cast<int64_t>(kp.size()), 2});
}

TEST(BitmapPipeline, PngOfTheDancerAnimatesLikeTheVectorDancer) {
  const svg::Scene scene =
      svg::normalize(svg::read_svg_file(std::string(ANICLIPART_SOURCE_DIR) + "/examples/clipart/dancer.svg"));
  const Rig vec = rig_scene(scene, coarse());
  ASSERT_EQ(vec.layers.size(), 1u);
  const KeypointInput same{vec.keypoints, vec.bones};
  const int frames = 6;
  const at::Tensor poses = make_poses(vec.keypoints, frames);
  // Vector frames.
  const at::Tensor vv = pose_layer(vec.layers[0], poses);
  deform::PointBinding b;
  std::vector<int64_t> layer, tri;
  std::vector<double> bary;
  for (const auto& pb : vec.bindings) {
    layer.push_back(pb.layer), tri.push_back(pb.triangle);
    bary.insert(bary.end(), pb.weights.begin(), pb.weights.end());
  }
  b.layer = at::tensor(layer, at::kLong);
  b.triangle = at::tensor(tri, at::kLong);
  b.bary = at::tensor(bary, at::kDouble).reshape({-1, 3});
  svg::Scene bound = scene;  // the rig's contours are the scene's (no subdivision): same point order
  const at::Tensor pts = deform::warp_layered({vv}, {faces_tensor(vec.layers[0].mesh)}, b);
  const std::vector<svg::Scene> vframes = deform::warp_scene(bound, pts);
  std::vector<at::Tensor> vector_frames;
  for (const auto& s : vframes) vector_frames.push_back(raster::render_scene(s, raster::fit_options(s, 256, 256)).to(at::kDouble));
  const at::Tensor V = at::stack(vector_frames);
  // Bitmap frames from a 1× and a 2× PNG of the same scene.
  for (int size : {256, 512}) {
    const imageio::ImageRgba8 png = to_image(raster::render_scene(scene, raster::fit_options(scene, size, size)));
    const Rig bit = rig_bitmap(png, coarse(), &same, "dancer.png");
    ASSERT_EQ(bit.keypoints.size(), vec.keypoints.size());
    const at::Tensor bv = pose_layer(bit.layers[0], poses);
    const at::Tensor B = render_bitmap_frames(bit, bv).to(at::kDouble);
    ASSERT_EQ(B.sizes(), V.sizes());
    const at::Tensor diff = (B - V).abs();
    const double rest_mean = diff[0].mean().item<double>();
    const double mean = diff.mean().item<double>();
    // Mean over the pixels either route covers (alpha > 0), where the difference lives.
    const at::Tensor cover = ((B.select(3, 3) > 0) | (V.select(3, 3) > 0)).to(at::kDouble).unsqueeze(3);
    const double mean_covered = (diff * cover).sum().item<double>() / (4 * cover.sum().item<double>());
    std::printf("  %d px PNG: mean |bitmap - vector| rest %.5f, all frames %.5f, covered pixels %.5f\n", size,
                rest_mean, mean, mean_covered);
    // Measured (6 frames, RGBA in [0, 1]): 1× PNG rest 0.00009, all 0.0033, covered 0.0129;
    // 2× PNG rest 0.00015, all 0.0012, covered 0.0047. The two meshes differ (one grown around the
    // path points, one around the alpha), so ARAP moves them slightly differently, and the 1×
    // texture blurs when resampled between texels.
    EXPECT_LT(rest_mean, 0.001) << size;
    EXPECT_LT(mean, 0.006) << size;
    EXPECT_LT(mean_covered, 0.025) << size;
  }
}

// Gradients flow from bitmap frames back to the ARAP handle targets (warp_texture's backward,
// then arap_solve's), finite and non-zero: the bitmap route can be optimized like the vector one.
TEST(BitmapPipeline, GradientReachesTheKeypointTargets) {
  const svg::Scene scene =
      svg::normalize(svg::read_svg_file(std::string(ANICLIPART_SOURCE_DIR) + "/examples/clipart/dancer.svg"));
  const imageio::ImageRgba8 png = to_image(raster::render_scene(scene, raster::fit_options(scene, 256, 256)));
  const Rig bit = rig_bitmap(png, coarse(), nullptr, "dancer.png");
  at::Tensor targets = make_poses(bit.keypoints, 2).requires_grad_(true);
  const at::Tensor frames = render_bitmap_frames(bit, pose_layer(bit.layers[0], targets));
  const at::Tensor loss = frames.select(3, 3).sum();
  const at::Tensor g = torch::autograd::grad({loss}, {targets})[0];
  EXPECT_TRUE(at::isfinite(g).all().item<bool>());
  EXPECT_GT(g.abs().max().item<double>(), 1e-3);
}

}  // namespace
}  // namespace aniclipart::rig
