# The Python module: `import primshade` (docs/python.md). A compiled extension
# `primshade._primshade` (pybind11, bindings over the public C++ API) and the pure-Python
# package around it (python/primshade), assembled in ${CMAKE_BINARY_DIR}/python so that
# PYTHONPATH=build/python works without installing.
#
# Debian's interpreter (/usr/bin/python3, with python3-numpy, python3-pytest and
# pybind11-dev) is the one used: a pyenv or virtualenv python3 first on PATH has neither
# numpy nor the headers this build expects. Override with -DPython3_EXECUTABLE=...
#
# Not built under PRIMSHADE_SANITIZE (the asan and fuzz presets): an ASan-instrumented
# extension needs an instrumented interpreter (or LD_PRELOAD of the ASan runtime into
# Debian's python3, which then reports CPython's own allocations as leaks).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the module is built for")
endif()
set(primshade_python_default OFF)
if(NOT PRIMSHADE_SANITIZE)
  find_package(Python3 3.9 QUIET COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.10 CONFIG QUIET)
    if(pybind11_FOUND)
      set(primshade_python_default ON)
    endif()
  endif()
endif()
option(PRIMSHADE_BUILD_PYTHON "Build the Python module (pybind11; default ON when pybind11 and Python 3 are found)"
  ${primshade_python_default})
if(NOT PRIMSHADE_BUILD_PYTHON)
  return()
endif()
if(PRIMSHADE_SANITIZE)
  message(FATAL_ERROR "PRIMSHADE_BUILD_PYTHON is not supported with PRIMSHADE_SANITIZE (python/CMakeLists.txt)")
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)

set(PRIMSHADE_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "Where the importable package is assembled")
set(PRIMSHADE_PYTHON_INSTALL_DIR
  "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
  CACHE STRING "Where `cmake --install` puts the primshade package, relative to the prefix")

# NO_EXTRAS: no LTO (it multiplies the link time on 2 cores for nothing measurable: the
# bindings only call into the libraries).
pybind11_add_module(primshade_python MODULE NO_EXTRAS src/module.cpp src/arrays.cpp src/bind_scene.cpp)
set_target_properties(primshade_python PROPERTIES
  OUTPUT_NAME _primshade
  LIBRARY_OUTPUT_DIRECTORY ${PRIMSHADE_PYTHON_DIR}/primshade
  CXX_VISIBILITY_PRESET hidden)
target_include_directories(primshade_python PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(primshade_python PRIVATE PRIMSHADE_VERSION="${PROJECT_VERSION}")
target_link_libraries(primshade_python PRIVATE primshade::core primshade::image primshade::geometry primshade::cpu primshade::lines
  primshade::render TBB::tbb)
primshade_warnings(primshade_python)
# The installed module finds the installed libraries relative to itself.
file(RELATIVE_PATH primshade_python_rpath "/prefix/${PRIMSHADE_PYTHON_INSTALL_DIR}/primshade"
  "/prefix/${CMAKE_INSTALL_LIBDIR}")
set_target_properties(primshade_python PROPERTIES INSTALL_RPATH "$ORIGIN/${primshade_python_rpath}")

# The pure-Python files, copied next to the extension at build time.
set(primshade_python_sources
  primshade/__init__.py
  primshade/_style.py
  primshade/_images.py
  primshade/__init__.pyi
  primshade/_primshade.pyi
  primshade/py.typed)
set(primshade_python_outputs)
foreach(f IN LISTS primshade_python_sources)
  add_custom_command(OUTPUT ${PRIMSHADE_PYTHON_DIR}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${PRIMSHADE_PYTHON_DIR}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  list(APPEND primshade_python_outputs ${PRIMSHADE_PYTHON_DIR}/${f})
endforeach()
add_custom_target(primshade_python_files ALL DEPENDS ${primshade_python_outputs})
add_dependencies(primshade_python primshade_python_files)

install(TARGETS primshade_python LIBRARY DESTINATION ${PRIMSHADE_PYTHON_INSTALL_DIR}/primshade COMPONENT python)
foreach(f IN LISTS primshade_python_sources)
  install(FILES ${f} DESTINATION ${PRIMSHADE_PYTHON_INSTALL_DIR}/primshade COMPONENT python)
endforeach()

if(PRIMSHADE_BUILD_TESTS)
  # pytest over python/tests and the example of docs/python.md, label `python`.
  # tests/run_pytest.py maps pytest's exit code 5 ("no tests collected") to a failure
  # message of its own, so an empty collection never passes silently.
  add_test(NAME python.pytest
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PRIMSHADE_PYTHON_DIR} PRIMSHADE_SOURCE_DIR=${PROJECT_SOURCE_DIR}
            PRIMSHADE_CLI=$<TARGET_FILE:primshade>
            ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_pytest.py ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.pytest PROPERTIES LABELS python TIMEOUT 600)
endif()
