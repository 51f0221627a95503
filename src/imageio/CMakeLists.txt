# imageio: PNG files (libpng) and the raster pictures SVG <image> elements embed (libjpeg-turbo,
# giflib, libwebp decoders).
aniclipart_add_module(imageio
  SOURCES png.cpp decode_image.cpp
  PUBLIC_DEPS aniclipart::core
  PRIVATE_DEPS PNG::PNG PkgConfig::ANICLIPART_JPEG PkgConfig::ANICLIPART_GIF PkgConfig::ANICLIPART_WEBP_DECODE ZLIB::ZLIB)
