primshade_test(core_style_tests unit SOURCES style_io_test.cpp curve_test.cpp LIBS primshade::core)
