# Tests of the svg module (fast), the corpus run (slow) and the CLI commands inspect / normalize.
aniclipart_add_test(svg_tests
  SOURCES
    number_lexer_test.cpp
    length_test.cpp
    parse_color_test.cpp
    parse_transform_test.cpp
    arc_to_cubics_test.cpp
    parse_path_data_test.cpp
    css_stylesheet_test.cpp
    style_test.cpp
    geometry_test.cpp
    shapes_test.cpp
    gradients_test.cpp
    document_size_test.cpp
    read_svg_test.cpp
    image_emitter_test.cpp
    filter_emitter_test.cpp
    normalize_test.cpp
    write_svg_test.cpp
    scene_compare_test.cpp
    sample_corpus_test.cpp
  DEPS aniclipart::svg aniclipart::imageio pugixml::pugixml)
# The tests of internal pieces (number lexer, CSS engine, style) include src/svg headers.
target_include_directories(svg_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)

aniclipart_add_test(svg_corpus_tests SOURCES corpus_test.cpp DEPS aniclipart::svg LABELS slow)

# The CLI test runs the built binary; it exists only when the CLI target is part of the build.
if(TARGET aniclipart)
  aniclipart_add_test(svg_cli_tests SOURCES cli_test.cpp DEPS aniclipart::svg)
  target_compile_definitions(svg_cli_tests PRIVATE ANICLIPART_CLI="$<TARGET_FILE:aniclipart>")
  add_dependencies(svg_cli_tests aniclipart)
endif()

# Rendering agreement with librsvg through rsvg-convert (slow; skips without rsvg-convert).
aniclipart_add_test(svg_rsvg_tests SOURCES rsvg_agreement_test.cpp DEPS aniclipart::svg PNG::PNG LABELS slow)
