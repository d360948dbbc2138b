find_package(GTest REQUIRED)
include(GoogleTest)

# primshade_test(NAME LABEL SOURCES... [LIBS ...]): one GoogleTest program; every test in
# it gets the CTest label LABEL. Tests run from the build's tests folder.
function(primshade_test name label)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    PRIMSHADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PRIMSHADE_CLI="$<TARGET_FILE:primshade>")
  primshade_warnings(${name})
  gtest_discover_tests(${name} PROPERTIES LABELS "${label}" DISCOVERY_TIMEOUT 60
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()

add_subdirectory(core)
add_subdirectory(image)
add_subdirectory(geometry)
add_subdirectory(cpu)
add_subdirectory(fit)
add_subdirectory(gl)
add_subdirectory(cli)
add_subdirectory(render)
add_subdirectory(editor)
add_subdirectory(gui)
add_subdirectory(blender)
add_subdirectory(web)
add_subdirectory(docs)
add_subdirectory(farm)
