// Options of the textured-mesh warp (raster/warp_texture.h, raster/warp_texture_rgba.h).
#pragma once

namespace aniclipart::raster {

/// How the mesh's canvas maps onto the output grid and onto the texture.
struct WarpTextureOptions {
  int width = 0, height = 0;     ///< output size in pixels (1..16384 each)
  double output_scale = 1;       ///< output pixels per canvas pixel
  double texture_scale = 1;      ///< texture pixels per canvas pixel
  double texture_offset_x = 0;   ///< texture pixel coordinates of the canvas origin:
  double texture_offset_y = 0;   ///< texture point = canvas point · texture_scale + offset
};

}  // namespace aniclipart::raster
