aniclipart_add_test(models_tests
  SOURCES
    safetensors_test.cpp
    weights_test.cpp
    clip_tokenizer_test.cpp
    clip_text_model_test.cpp
    clip_model_test.cpp
    unet3d_test.cpp
    vae_test.cpp
    ddim_test.cpp
    text_to_video_test.cpp
  DEPS aniclipart::models)
