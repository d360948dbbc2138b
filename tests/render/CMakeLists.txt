primshade_test(render_tests render SOURCES render_test.cpp LIBS primshade::render primshade::geometry PkgConfig::STB)
