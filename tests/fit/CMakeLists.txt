primshade_test(fit_tests unit SOURCES fit_test.cpp LIBS primshade::fit)
target_include_directories(fit_tests PRIVATE ${PROJECT_SOURCE_DIR})
