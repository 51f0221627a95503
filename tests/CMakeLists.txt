# Tests mirror the sources: tests/<module>/<file>_test.cpp. Labels: fast (default suite), slow
# (full-size networks, whole corpora), cuda (skips without a GPU).
add_library(aniclipart_test_support INTERFACE)
target_include_directories(aniclipart_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
foreach(m core imageio svg raster models rig motion deform guidance video vector_anim anim eval animate studio batch)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/CMakeLists.txt AND TARGET aniclipart_${m})
    add_subdirectory(${m})
  endif()
endforeach()
# Tests of the command-line tool itself (exit codes, outputs).
if(TARGET aniclipart AND TARGET aniclipart_imageio AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
