aniclipart_add_test(guidance_tests
  SOURCES augment_test.cpp video_sds_test.cpp image_sds_test.cpp xclip_loss_test.cpp
  DEPS aniclipart::guidance)
