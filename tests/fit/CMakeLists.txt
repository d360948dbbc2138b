primshade_test(fit_tests unit SOURCES fit_test.cpp LIBS primshade::fit)
target_include_directories(fit_tests PRIVATE ${PROJECT_SOURCE_DIR})
# The CLI's fit and bake matcap end to end.
primshade_test(fit_cli_tests cli SOURCES fit_cli_test.cpp LIBS primshade::image primshade::core)
target_include_directories(fit_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(fit_cli_tests primshade)
