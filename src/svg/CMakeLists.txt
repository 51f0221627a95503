# svg: SVG import to svg::Scene, normalization, Scene → SVG writer. No LibTorch.
aniclipart_add_module(svg
  SOURCES
    number_lexer.cpp
    length.cpp
    parse_color.cpp
    named_colors.cpp
    parse_transform.cpp
    arc_to_cubics.cpp
    parse_path_data.cpp
    geometry.cpp
    shapes.cpp
    css_stylesheet.cpp
    style.cpp
    gradients.cpp
    document_size.cpp
    scene_builder.cpp
    shape_emitter.cpp
    mask_emitter.cpp
    pattern_emitter.cpp
    marker_emitter.cpp
    fonts.cpp
    text_emitter.cpp
    image_emitter.cpp
    filter_emitter.cpp
    read_svg.cpp
    normalize.cpp
    write_svg.cpp
    scene_compare.cpp
  PUBLIC_DEPS aniclipart::core
  PRIVATE_DEPS aniclipart::imageio pugixml::pugixml PkgConfig::ANICLIPART_FONTS)
