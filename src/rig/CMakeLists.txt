find_package(CGAL REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
set(_rig_svg_dep)
if(TARGET aniclipart::svg)
  set(_rig_svg_dep aniclipart::svg)
endif()
aniclipart_add_module(rig
  SOURCES
    outline.cpp
    silhouette.cpp
    straight_skeleton.cpp
    medial_tree.cpp
    human_template.cpp
    detect_keypoints.cpp
    keypoint_files.cpp
    triangulate.cpp
    bind_points.cpp
    layers.cpp
    rig.cpp
    rig_json.cpp
    overlay.cpp
    rig_input.cpp
    rig_quality.cpp
  PUBLIC_DEPS aniclipart::core aniclipart::raster_core aniclipart::imageio
  PRIVATE_DEPS ${_rig_svg_dep} CGAL::CGAL ${OpenCV_LIBS} nlohmann_json::nlohmann_json pugixml::pugixml)
target_include_directories(aniclipart_rig SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# Bitmap rigs as tensors (texture, rest mesh) and their rendering through the textured-mesh warp:
# the LibTorch side of the rig, apart so that rigging itself needs no LibTorch.
aniclipart_add_module(rig_bitmap
  SOURCES bitmap.cpp
  PUBLIC_DEPS aniclipart::rig aniclipart::raster aniclipart::imageio
  PRIVATE_DEPS ${_rig_svg_dep}
  PCH_TORCH)
