primshade_test(core_style_tests unit SOURCES style_read_test.cpp style_write_test.cpp style_errors_test.cpp curve_test.cpp
  style_materials_test.cpp LIBS primshade::core)
primshade_test(core_model_tests unit SOURCES shading_test.cpp anchor_test.cpp profile_plot_test.cpp look_at_camera_test.cpp
  camera_test.cpp LIBS primshade::core)
primshade_test(core_limits_tests unit SOURCES limits_test.cpp file_io_test.cpp memory_test.cpp text_test.cpp LIBS primshade::core)
primshade_test(core_schema_tests unit SOURCES schema_test.cpp LIBS primshade::core nlohmann_json::nlohmann_json)
primshade_test(core_camera_fit_tests unit SOURCES camera_fit_test.cpp LIBS primshade::core)
primshade_test(core_preset_tests unit SOURCES presets_test.cpp LIBS primshade::core)
primshade_test(core_assert_tests unit SOURCES assert_test.cpp LIBS primshade::core)
