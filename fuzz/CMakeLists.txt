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

# The SVG importer: its own sources are instrumented too, so that coverage guides the fuzzer.
if(TARGET aniclipart_svg AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/svg_parser_fuzz.cpp)
  target_compile_options(aniclipart_svg PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
  aniclipart_add_fuzzer(svg_parser_fuzz aniclipart_svg)
endif()
