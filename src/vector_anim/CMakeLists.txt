# vector_anim: editable vector animation outputs (animated SVG, Lottie, dotLottie, HTML preview). No LibTorch.
aniclipart_add_module(vector_anim
  SOURCES
    vector_animation.cpp
    frame_values.cpp
    animated_svg.cpp
    lottie.cpp
    html_preview.cpp
  PUBLIC_DEPS aniclipart::core aniclipart::svg
  PRIVATE_DEPS aniclipart::imageio nlohmann_json::nlohmann_json PkgConfig::ANICLIPART_LIBZIP)
