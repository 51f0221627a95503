# Tests of the imageio module: the picture decoders behind SVG <image>.
aniclipart_add_test(imageio_tests SOURCES decode_image_test.cpp DEPS aniclipart::imageio)
