# The Python module `aniclipart` (pybind11 from Debian, against Debian's LibTorch and libtorch_python, so
# torch tensors cross without copies and autograd runs through our operators). Built into
# <build>/python/aniclipart/ next to the package's .py files, so PYTHONPATH=<build>/python works, and
# installed by `pip install --no-build-isolation ./python` (python/setup.py drives this CMake tree).
# Debian's interpreter (it sees python3-torch); a `python3` earlier on PATH may be another one.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for")
endif()
if(NOT DEFINED PYTHON_EXECUTABLE)
  set(PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE FILEPATH "the Python pybind11 builds for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
find_library(ANICLIPART_TORCH_PYTHON torch_python PATHS ${TORCH_INSTALL_PREFIX}/lib /usr/lib/x86_64-linux-gnu)
if(NOT (Python3_FOUND AND pybind11_FOUND AND ANICLIPART_TORCH_PYTHON))
  message(STATUS "aniclipart: the Python module is skipped (needs python3-dev, pybind11-dev and libtorch_python)")
  return()
endif()

pybind11_add_module(_aniclipart MODULE NO_EXTRAS src/module.cpp src/scene.cpp src/rig.cpp src/animation.cpp)
target_link_libraries(_aniclipart PRIVATE aniclipart::animate aniclipart::anim aniclipart::rig aniclipart::rig_bitmap aniclipart::svg
  aniclipart::raster aniclipart::deform aniclipart::eval aniclipart::imageio aniclipart::core aniclipart_torch ${ANICLIPART_TORCH_PYTHON}
  nlohmann_json::nlohmann_json)
target_compile_definitions(_aniclipart PRIVATE TORCH_EXTENSION_NAME=_aniclipart)
set(pkg ${CMAKE_CURRENT_BINARY_DIR}/aniclipart)
set_target_properties(_aniclipart PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${pkg})
# The package's Python files next to the extension, refreshed whenever one changes (a target of their own,
# since the extension need not relink for a .py edit).
file(GLOB py_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/aniclipart/*.py)
set(py_copies)
foreach(f ${py_files} ${CMAKE_CURRENT_SOURCE_DIR}/pydiffvg/__init__.py)
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${f})
  string(REPLACE "pydiffvg/" "shim/pydiffvg/" rel ${rel})
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${rel}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${CMAKE_CURRENT_BINARY_DIR}/${rel} DEPENDS ${f})
  list(APPEND py_copies ${CMAKE_CURRENT_BINARY_DIR}/${rel})
endforeach()
add_custom_target(aniclipart_python_files ALL DEPENDS ${py_copies})
add_dependencies(_aniclipart aniclipart_python_files)
# `cmake --install <build> --component python` (scripts/install-python.sh): into the interpreter's own
# site-packages (/usr/local/lib/python3.11/dist-packages for Debian's /usr/bin/python3; no pip, so no
# PEP 668 override). The top-level `pydiffvg` shim only with -DANICLIPART_INSTALL_PYDIFFVG_SHIM=ON.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE _site OUTPUT_STRIP_TRAILING_WHITESPACE)
set(ANICLIPART_PYTHON_SITE "${_site}" CACHE PATH "where `cmake --install --component python` puts the module")
option(ANICLIPART_INSTALL_PYDIFFVG_SHIM "also install the top-level `pydiffvg` package (aniclipart.pydiffvg)" OFF)
install(TARGETS _aniclipart LIBRARY DESTINATION ${ANICLIPART_PYTHON_SITE}/aniclipart COMPONENT python)
install(FILES ${py_files} DESTINATION ${ANICLIPART_PYTHON_SITE}/aniclipart COMPONENT python)
if(ANICLIPART_INSTALL_PYDIFFVG_SHIM)
  install(FILES pydiffvg/__init__.py DESTINATION ${ANICLIPART_PYTHON_SITE}/pydiffvg COMPONENT python)
endif()

# pytest (python3-pytest) over python/tests, against this build's module and CLI.
if(ANICLIPART_BUILD_TESTS AND TARGET aniclipart)
  add_test(NAME python_tests.pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_tests.pytest PROPERTIES LABELS "python"
    ENVIRONMENT "OPENBLAS_NUM_THREADS=1;PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};ANICLIPART_CLI=$<TARGET_FILE:aniclipart>;ANICLIPART_SOURCE_DIR=${PROJECT_SOURCE_DIR};ANICLIPART_SHARED_DIR=${ANICLIPART_SHARED_DIR}"
    TIMEOUT 600)
endif()
