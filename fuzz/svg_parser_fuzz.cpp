// libFuzzer target for the SVG importer (and the plain renderer behind it: pictures, filters,
// masks): any byte string must either parse or throw aniclipart::Error; anything else (crash, hang,
// sanitizer report, other exception) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "aniclipart/core/error.h"
#include "aniclipart/raster/render_rgba.h"
#include "aniclipart/svg/normalize.h"
#include "aniclipart/svg/read_svg.h"
#include "aniclipart/svg/write_svg.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  aniclipart::svg::ReadOptions options;
  options.max_elements = 4000;  // keep each input fast under the sanitizers (patterns and markers
                                 // multiply elements); the limits themselves are tested elsewhere
  options.max_points = 50000;
  try {
    const aniclipart::svg::Scene scene = aniclipart::svg::read_svg_string(text, "fuzz.svg", options);
    // The writer's output must always be readable again.
    const std::string written = aniclipart::svg::write_svg(scene);
    (void)aniclipart::svg::read_svg_string(written, "written.svg");
    aniclipart::svg::NormalizeOptions n;
    n.max_segment_length = 50;
    (void)aniclipart::svg::normalize(scene, n);
    // Render it small (pictures, filters, masks through the plain renderer).
    aniclipart::raster::RenderOptions r;
    r.width = r.height = 32;
    r.view = aniclipart::svg::Affine::scale(32 / scene.width, 32 / scene.height);
    (void)aniclipart::raster::render_scene_rgba(scene, r);
  } catch (const aniclipart::Error&) {
  }
  return 0;
}
