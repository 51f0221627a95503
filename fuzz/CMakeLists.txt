# libFuzzer targets: configure with -DANICLIPART_BUILD_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ (one target per
# parser; each is added only when its library target exists).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "ANICLIPART_BUILD_FUZZ needs clang (libFuzzer); fuzz targets skipped")
  return()
endif()

function(aniclipart_add_fuzzer name lib)
  if(TARGET ${lib} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
    add_executable(${name} ${name}.cpp)
    target_link_libraries(${name} PRIVATE ${lib})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  endif()
endfunction()

aniclipart_add_fuzzer(safetensors_fuzz aniclipart_models)

# The SVG importer and the plain renderer: their own sources are instrumented too (the picture
# decoders' module as well), so that coverage guides the fuzzer.
if(TARGET aniclipart_svg AND TARGET aniclipart_raster_core AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/svg_parser_fuzz.cpp)
  foreach(lib aniclipart_svg aniclipart_raster_core aniclipart_imageio)
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
  endforeach()
  aniclipart_add_fuzzer(svg_parser_fuzz aniclipart_svg)
  target_link_libraries(svg_parser_fuzz PRIVATE aniclipart_raster_core)
endif()

# anim.json and baking (anim_core: the parser, the Eigen deformers, the plain renderer, bitmap warp).
if(TARGET aniclipart_anim_core AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/animation_fuzz.cpp)
  foreach(lib aniclipart_anim_core aniclipart_deform_core aniclipart_deform_cpu aniclipart_motion_core)
    if(TARGET ${lib})
      target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
    endif()
  endforeach()
  aniclipart_add_fuzzer(animation_fuzz aniclipart_anim_core)
endif()
