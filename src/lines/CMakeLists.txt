# primshade::lines: ink lines (SPEC §6b): edges on the mesh, visibility against a depth
# image, strokes, their analytic raster and SVG. No GL: the render module hands it the
# G-buffer's depth and composites its strokes for GL and CPU shading alike.
add_library(primshade_lines edges.cpp intersections.cpp contours.cpp strokes.cpp image_lines.cpp draw.cpp svg.cpp)
add_library(primshade::lines ALIAS primshade_lines)
set_target_properties(primshade_lines PROPERTIES EXPORT_NAME lines OUTPUT_NAME primshade_lines POSITION_INDEPENDENT_CODE ON)
target_link_libraries(primshade_lines PUBLIC primshade_core primshade_geometry primshade_image PRIVATE TBB::tbb)
primshade_warnings(primshade_lines)
install(TARGETS primshade_lines EXPORT primshadeTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
