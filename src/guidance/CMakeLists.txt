# The guidance module: the video SDS loss (text-to-video diffusion prior) with the official frame
# augmentation, the image SDS ablation (Stable Diffusion 1.x), and the X-CLIP loss ablation. LibTorch alone (one of the GPU-relevant modules).
aniclipart_add_module(guidance
  SOURCES augment.cpp video_sds.cpp image_sds.cpp xclip_loss.cpp
  PUBLIC_DEPS aniclipart::core aniclipart::models aniclipart_torch
  PCH_TORCH)
