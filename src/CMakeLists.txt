# One folder and one library target per module (docs/architecture.md). Modules that need Debian-only
# dependencies are skipped with ANICLIPART_TORCH_ONLY.
set(ANICLIPART_TORCH_MODULES core raster motion deform_core models guidance)
set(ANICLIPART_FULL_MODULES svg rig deform motion_io animate export eval)
foreach(m core svg raster models rig motion deform guidance export animate eval)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/CMakeLists.txt)
    list(FIND ANICLIPART_FULL_MODULES ${m} _full)
    if(NOT (ANICLIPART_TORCH_ONLY AND _full GREATER -1))
      add_subdirectory(${m})
    endif()
  endif()
endforeach()
