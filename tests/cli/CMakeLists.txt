primshade_test(cli_tests cli SOURCES cli_test.cpp LIBS primshade::core primshade::image)
target_include_directories(cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(cli_tests primshade)
