# studio: `aniclipart studio`, the local web app (cpp-httplib server, JSON API, the page in assets/
# embedded into the library at build time).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

file(GLOB studio_assets CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/assets/*)
list(APPEND studio_assets ${PROJECT_SOURCE_DIR}/examples/clipart/dancer.svg)
set(studio_assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/studio_assets.cpp)
string(REPLACE ";" "|" studio_assets_arg "${studio_assets}")
add_custom_command(OUTPUT ${studio_assets_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${studio_assets_cpp} -DFILES=${studio_assets_arg}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
  VERBATIM
  DEPENDS ${studio_assets} ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
  COMMENT "Embedding the studio page")

aniclipart_add_module(studio
  SOURCES workspace.cpp projects.cpp runs.cpp server.cpp ${studio_assets_cpp}
  PUBLIC_DEPS aniclipart::core
  PRIVATE_DEPS aniclipart::animate aniclipart::anim aniclipart::rig aniclipart::rig_bitmap aniclipart::svg aniclipart::imageio
               aniclipart::deform aniclipart::raster aniclipart::vector_anim aniclipart::video
               nlohmann_json::nlohmann_json PkgConfig::CPP_HTTPLIB PkgConfig::ANICLIPART_LIBZIP aniclipart_torch)

# Page development: serve src/studio/assets/ live (edit, reload the page) instead of the embedded copies.
option(ANICLIPART_STUDIO_LIVE_ASSETS "studio serves its page from the source folder (development)" OFF)
if(ANICLIPART_STUDIO_LIVE_ASSETS)
  target_compile_definitions(aniclipart_studio PRIVATE ANICLIPART_STUDIO_ASSETS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/assets")
endif()
