// rig_bitmap and bitmap rig.json: a PNG rendered from examples/clipart/dancer.svg rigged from its
// alpha, the automatic rigs' properties on figures drawn as PNGs, the identity warp reproducing it, placement of non-square images, bad PNGs, the
// self-contained rig.json round trip.
#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/imageio/png.h"
#include "aniclipart/raster/render.h"
#include "aniclipart/raster/warp_texture.h"
#include "aniclipart/rig/bitmap.h"
#include "aniclipart/rig/keypoint_files.h"
#include "aniclipart/rig/rig.h"
#include "aniclipart/rig/rig_json.h"
#include "aniclipart/rig/rig_quality.h"
#include "aniclipart/rig/triangulate.h"
#include "aniclipart/svg/normalize.h"
#include "aniclipart/svg/read_svg.h"
#include "rig/rig_checks.h"
#include "rig/rig_scenes.h"
#include "test_paths.h"

namespace aniclipart::rig {
namespace {

svg::Scene dancer() {
  return svg::normalize(svg::read_svg_file(std::string(ANICLIPART_SOURCE_DIR) + "/examples/clipart/dancer.svg"));
}

imageio::ImageRgba8 to_image(const at::Tensor& premultiplied) {
  const at::Tensor rgba = raster::to_straight_rgba8(premultiplied).contiguous();
  imageio::ImageRgba8 img;
  img.height = static_cast<int>(rgba.size(0));
  img.width = static_cast<int>(rgba.size(1));
  img.pixels.assign(rgba.data_ptr<uint8_t>(), rgba.data_ptr<uint8_t>() + rgba.numel());
  return img;
}

imageio::ImageRgba8 render_png(const svg::Scene& s, int size) {
  return to_image(raster::render_scene(s, raster::fit_options(s, size, size)));
}

at::Tensor image_tensor(const imageio::ImageRgba8& img) {
  return raster::texture_from_straight_rgba8(
      at::from_blob(const_cast<uint8_t*>(img.pixels.data()), {img.height, img.width, 4}, at::kByte), at::kDouble);
}

TEST(RigBitmap, FiguresFromAlphaHaveTheVectorRigsProperties) {
  // The same figures as PNGs (512 px): one skeleton per part, bones inside, the person template
  // where the SVG route finds it, and keypoints within a few pixels of the SVG route's.
  const std::vector<std::pair<const char*, svg::Scene>> figures{{"dancer", dancer()},
                                                                {"waving person", test::figure_scene(test::waving_person_joints(), 15, 5, 4)},
                                                                {"quadruped", test::animal_scene()},
                                                                {"snake", test::snake_scene()},
                                                                {"ring", test::ring_scene()}};
  for (const auto& [name, scene] : figures) {
    SCOPED_TRACE(name);
    const Rig vec = rig_scene(scene, RigOptions{});
    const Rig bmp = rig_bitmap(render_png(scene, 512), RigOptions{}, nullptr, std::string(name) + ".png");
    const RigQuality q = assess_rig(bmp);
    EXPECT_TRUE(q.one_skeleton_per_part()) << (q.problems.empty() ? "" : q.problems[0]);
    if (bmp.rig_template == "none") EXPECT_EQ(q.tree_parts, q.parts);
    EXPECT_GE(q.mean_inside, 0.95);
    EXPECT_GE(q.min_inside, 0.75);
    EXPECT_EQ(bmp.rig_template, vec.rig_template);
    EXPECT_EQ(bmp.keypoint_names, vec.keypoint_names);
    EXPECT_LT(mean_nearest_distance(bmp.keypoints, vec.keypoints), 6);
    EXPECT_LT(mean_nearest_distance(vec.keypoints, bmp.keypoints), 6);
  }
}

TEST(RigBitmap, DancerRigsFromAlphaWithKeypointsAsVertices) {
  const imageio::ImageRgba8 img = render_png(dancer(), 256);
  RigOptions o;
  const Rig r = rig_bitmap(img, o, nullptr, "dancer.png");
  EXPECT_TRUE(is_bitmap_rig(r));
  EXPECT_EQ(r.width, 256);
  EXPECT_EQ(r.height, 256);
  EXPECT_DOUBLE_EQ(r.bitmap.texture_scale, 1.0);
  EXPECT_DOUBLE_EQ(r.bitmap.texture_offset_x, 0.0);
  ASSERT_EQ(r.layers.size(), 1u);
  EXPECT_TRUE(r.contours.empty());
  EXPECT_TRUE(r.bindings.empty());
  EXPECT_GE(r.keypoints.size(), 3u);
  EXPECT_LE(r.keypoints.size(), 60u);
  const RigLayer& l = r.layers[0];
  ASSERT_EQ(l.keypoint_vertices.size(), r.keypoints.size());
  for (size_t i = 0; i < r.keypoints.size(); ++i) {
    EXPECT_EQ(l.mesh.vertices[l.keypoint_vertices[i]].x, r.keypoints[i].x);
    EXPECT_EQ(l.mesh.vertices[l.keypoint_vertices[i]].y, r.keypoints[i].y);
  }
  for (int t = 0; t < static_cast<int>(l.mesh.triangles.size()); ++t) {
    EXPECT_LE(triangle_area(l.mesh, t), o.max_area * (1 + 1e-9));
    EXPECT_GE(triangle_min_angle(l.mesh, t), o.min_angle - 1e-6);
  }
}

// Identity pose: the warp gives back the image (1× texture), or its 2×2 box filter (2× texture).
// Pixels whose centre is in the mesh sample at their own texel centre(s), so only float rounding
// remains; the mesh reaches past the antialiased edge, so no pixel with alpha > 0 lies outside it.
TEST(RigBitmap, IdentityPoseReproducesTheImage) {
  const svg::Scene s = dancer();
  for (int size : {256, 512}) {
    const imageio::ImageRgba8 img = render_png(s, size);
    const Rig r = rig_bitmap(img, RigOptions{}, nullptr, "dancer.png");
    const BitmapMesh b = bitmap_mesh(r, at::kFloat);
    const at::Tensor out = raster::warp_texture(b.texture, b.rest_vertices, b.faces,
                                                b.rest_vertices.to(at::kFloat).unsqueeze(0), b.options)[0]
                               .to(at::kDouble);
    ASSERT_EQ(out.size(0), 256);
    // The reference is the texture at the canvas grid. `covered`: 1 where a pixel centre is in the
    // mesh (a warp of an opaque texture that every vertex samples at its middle).
    at::Tensor ref = image_tensor(img);
    if (size == 512) ref = ref.reshape({256, 2, 256, 2, 4}).mean({1, 3});  // bilinear at 2× = 2×2 box
    const at::Tensor covered =
        raster::warp_texture(at::ones({4, 4, 4}, at::kFloat), b.rest_vertices, b.faces,
                             b.rest_vertices.to(at::kFloat).unsqueeze(0),
                             [&] {
                               raster::WarpTextureOptions o = b.options;
                               o.texture_scale = 1e-6, o.texture_offset_x = o.texture_offset_y = 2;
                               return o;
                             }())[0]
            .select(2, 3)
            .to(at::kDouble)
            .unsqueeze(2);
    const double inside = ((out - ref).abs() * covered).max().item<double>();
    const double outside = ((out - ref).abs() * (1 - covered)).max().item<double>();
    const double mean = (out - ref).abs().mean().item<double>();
    std::printf("  %d px PNG: identity max |error| inside the mesh %.3g, outside %.3g, mean %.3g\n", size, inside,
                outside, mean);
    // Inside: float32 rounding of the texture coordinates only (measured 2.2e-5 and 2.6e-5, i.e. 0.007/255).
    EXPECT_LT(inside, 1e-4) << size;
    // Outside: nothing to lose — the mesh reaches past every pixel with alpha > 0 (measured: 0).
    EXPECT_EQ(outside, 0.0) << size;
    EXPECT_LT(mean, 1e-6) << size;
    EXPECT_EQ(((ref.select(2, 3) > 0).to(at::kDouble) * (1 - covered.squeeze(2))).sum().item<double>(), 0.0) << size;
  }
}

TEST(RigBitmap, NonSquareImageIsCentredLikeFrameToCanvas) {
  // A 200 × 100 image with an opaque ellipse: canvas 256², s = 1.28, centred vertically.
  imageio::ImageRgba8 img;
  img.width = 200, img.height = 100;
  img.pixels.assign(200 * 100 * 4, 0);
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 200; ++x) {
      const double dx = (x + 0.5 - 100) / 80, dy = (y + 0.5 - 50) / 35;
      if (dx * dx + dy * dy < 1)
        for (int c = 0; c < 4; ++c) img.pixels[(y * 200 + x) * 4 + c] = c == 3 ? 255 : 90;
    }
  const Rig r = rig_bitmap(img, RigOptions{}, nullptr, "wide.png");
  EXPECT_DOUBLE_EQ(r.bitmap.texture_scale, 200.0 / 256);
  // The image point (x, y) and frame_to_canvas agree through the texture mapping.
  const svg::Vec2 c = frame_to_canvas({{30, 70}}, 0, 0, 200, 100, 256)[0];
  EXPECT_NEAR(c.x * r.bitmap.texture_scale + r.bitmap.texture_offset_x, 30, 1e-9);
  EXPECT_NEAR(c.y * r.bitmap.texture_scale + r.bitmap.texture_offset_y, 70, 1e-9);
  // The mesh spans the ellipse (160 × 70 image px = 204.8 × 89.6 canvas px) plus the margin, centred.
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const auto& v : r.layers[0].mesh.vertices)
    x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
  EXPECT_NEAR(x0, 128 - 102.4, 2.0);
  EXPECT_NEAR(x1, 128 + 102.4, 2.0);
  EXPECT_NEAR(y0, 128 - 44.8, 2.0);
  EXPECT_NEAR(y1, 128 + 44.8, 2.0);
  for (const auto& k : r.keypoints) EXPECT_NEAR(k.y, 128, 44.8);
}

Error rig_error(const imageio::ImageRgba8& img, const KeypointInput* kp = nullptr) {
  try {
    rig_bitmap(img, RigOptions{}, kp, "bad.png");
  } catch (const Error& e) {
    return e;
  }
  return Error(ErrorKind::Internal, "no error");
}

TEST(RigBitmap, OpaqueTransparentAndEmptyImagesAreInputErrorsNamingTheFile) {
  imageio::ImageRgba8 img;
  img.width = img.height = 32;
  img.pixels.assign(32 * 32 * 4, 255);  // fully opaque (an RGB PNG reads like this)
  Error e = rig_error(img);
  EXPECT_EQ(e.kind(), ErrorKind::BadInput);
  EXPECT_NE(std::string(e.what()).find("bad.png: "), std::string::npos);
  EXPECT_NE(std::string(e.what()).find("no transparency"), std::string::npos) << e.what();
  for (size_t i = 3; i < img.pixels.size(); i += 4) img.pixels[i] = 100;  // all below 50 %
  e = rig_error(img);
  EXPECT_EQ(e.kind(), ErrorKind::BadInput);
  EXPECT_NE(std::string(e.what()).find("bad.png: the PNG is fully transparent"), std::string::npos) << e.what();
  e = rig_error(imageio::ImageRgba8{});
  EXPECT_EQ(e.kind(), ErrorKind::BadInput);
  EXPECT_NE(std::string(e.what()).find("bad.png"), std::string::npos);
}

TEST(RigBitmap, GivenKeypointsOutsideTheShapeAreRejected) {
  const imageio::ImageRgba8 img = render_png(dancer(), 256);
  KeypointInput kp{{{128, 128}, {128, 100}, {2, 2}}, {{0, 1}}};
  const Error e = rig_error(img, &kp);
  EXPECT_EQ(e.kind(), ErrorKind::BadInput);
  EXPECT_NE(std::string(e.what()).find("keypoint 2"), std::string::npos) << e.what();
}

TEST(RigJson, BitmapRigRoundTripsWithItsImage) {
  const imageio::ImageRgba8 img = render_png(dancer(), 200);  // 200 px: texture_scale 200/256
  const Rig r = rig_bitmap(img, RigOptions{}, nullptr, "dancer.png");
  const std::string text = rig_to_json(r);
  EXPECT_NE(text.find("\"png_base64\""), std::string::npos);
  const Rig back = rig_from_json(text, "rig.json");
  ASSERT_TRUE(is_bitmap_rig(back));
  EXPECT_EQ(back.bitmap.image.width, 200);
  EXPECT_EQ(back.bitmap.image.height, 200);
  EXPECT_TRUE(back.bitmap.image.pixels == img.pixels);
  EXPECT_DOUBLE_EQ(back.bitmap.texture_scale, r.bitmap.texture_scale);
  EXPECT_DOUBLE_EQ(back.bitmap.texture_offset_x, r.bitmap.texture_offset_x);
  EXPECT_EQ(back.keypoints.size(), r.keypoints.size());
  EXPECT_EQ(back.layers[0].mesh.triangles, r.layers[0].mesh.triangles);
  EXPECT_EQ(rig_to_json(back), text);
  // A vector rig.json has no "source" (as every file written before bitmap rigs) and loads as an SVG rig.
  Rig vec = back;
  vec.source_kind = SourceKind::Svg;
  const Rig vec_back = rig_from_json(rig_to_json(vec), "old.json");
  EXPECT_FALSE(is_bitmap_rig(vec_back));
  EXPECT_EQ(rig_to_json(vec).find("\"source\""), std::string::npos);
}

TEST(RigJson, BadBitmapSourceIsAnInputError) {
  imageio::ImageRgba8 img = render_png(dancer(), 64);
  const std::string text = rig_to_json(rig_bitmap(img, RigOptions{}, nullptr, "d.png"));
  auto expect_bad = [&](const std::string& from, const std::string& to, const std::string& what) {
    test::expect_rig_json_refused(text, from, to, "broken.json", what);
  };
  expect_bad("\"png_base64\":\"", "\"png_base64\":\"!!!!", "base64");
  expect_bad("\"png_base64\":\"iVBOR", "\"png_base64\":\"AAAAA", "PNG");
  expect_bad("\"kind\":\"png\"", "\"kind\":\"jpeg\"", "kind");
}

}  // namespace
}  // namespace aniclipart::rig
