primshade_test(lines_tests unit SOURCES lines_test.cpp intersections_test.cpp contours_test.cpp LIBS primshade::lines primshade::geometry primshade::core TBB::tbb)
