primshade_test(render_tests "render;gl" SOURCES render_test.cpp LIBS primshade::render primshade::geometry PkgConfig::STB)
