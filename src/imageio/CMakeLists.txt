aniclipart_add_module(imageio
  SOURCES png.cpp
  PUBLIC_DEPS aniclipart::core
  PRIVATE_DEPS PNG::PNG)
