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
    bitmap.cpp
    rig_input.cpp
    rig_quality.cpp
  PUBLIC_DEPS aniclipart::core aniclipart::raster aniclipart::imageio
  PRIVATE_DEPS ${_rig_svg_dep} CGAL::CGAL ${OpenCV_LIBS} nlohmann_json::nlohmann_json pugixml::pugixml)
target_include_directories(aniclipart_rig SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
