# The models module: weights I/O, tokenizer, text encoder, CLIP/X-CLIP, UNet3D, VAE, schedulers.
# Builds with LibTorch alone; nlohmann-json is header-only (found as a package, or as a bare include dir).
if(NOT TARGET nlohmann_json::nlohmann_json)
  find_package(nlohmann_json 3 QUIET)
endif()
if(NOT TARGET nlohmann_json::nlohmann_json)
  find_path(ANICLIPART_NLOHMANN_INCLUDE nlohmann/json.hpp REQUIRED)
  add_library(nlohmann_json::nlohmann_json INTERFACE IMPORTED)
  target_include_directories(nlohmann_json::nlohmann_json INTERFACE ${ANICLIPART_NLOHMANN_INCLUDE})
endif()

set(models_sources
  io/safetensors.cpp
  io/weights.cpp
  io/model_resolve.cpp
  nn/layers.cpp
  text/unicode.cpp
  text/clip_tokenizer.cpp
  text/clip_text_model.cpp
  clip/clip_config.cpp
  clip/clip_layers.cpp
  clip/clip_model.cpp
  clip/xclip_model.cpp
  clip/image_preprocess.cpp
  unet3d/conv_norm.cpp
  unet3d/attention.cpp
  unet3d/resnet.cpp
  unet3d/transformer.cpp
  unet3d/blocks.cpp
  unet3d/unet3d_config.cpp
  unet3d/unet3d.cpp
  unet2d/unet2d_config.cpp
  unet2d/unet2d.cpp
  vae/vae_config.cpp
  vae/vae_blocks.cpp
  vae/autoencoder_kl.cpp
  scheduler/ddim.cpp
  pipeline/text_to_video.cpp
  pipeline/text_to_image.cpp
)
aniclipart_add_module(models
  SOURCES ${models_sources}
  PUBLIC_DEPS aniclipart::core aniclipart_torch
  PRIVATE_DEPS nlohmann_json::nlohmann_json
  PCH_TORCH)
