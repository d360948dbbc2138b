# primshade::render: the render pipeline (camera framing, G-buffer, shading, supersampling).
add_library(primshade_render render.cpp crop.cpp scene_source.cpp sequence.cpp validate.cpp view.cpp)
add_library(primshade::render ALIAS primshade_render)
set_target_properties(primshade_render PROPERTIES EXPORT_NAME render OUTPUT_NAME primshade_render POSITION_INDEPENDENT_CODE ON)
target_link_libraries(primshade_render PUBLIC primshade_core primshade_image primshade_cpu primshade_geometry primshade_lines
  PRIVATE primshade_gl TBB::tbb)
primshade_warnings(primshade_render)
install(TARGETS primshade_render EXPORT primshadeTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
