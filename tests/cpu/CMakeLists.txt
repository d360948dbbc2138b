primshade_test(cpu_tests unit SOURCES engine_test.cpp encode_test.cpp kernel_test.cpp smoothing_test.cpp
  screen_curvature_test.cpp xtoon_test.cpp albedo_test.cpp shadow_test.cpp shade_cache_test.cpp LIBS primshade::cpu hwy::hwy)
target_include_directories(cpu_tests PRIVATE ${PROJECT_SOURCE_DIR})
