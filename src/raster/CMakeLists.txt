aniclipart_add_module(raster
  SOURCES
    flatten.cpp
    stroke_outline.cpp
    paint_kernel.cpp
    render.cpp
    layer_geometry.cpp
    rasterize_cpu.cpp
    rasterize.cpp
    warp_texture_cpu.cpp
    warp_texture.cpp
  PUBLIC_DEPS aniclipart::core aniclipart_torch
  PCH_TORCH)
