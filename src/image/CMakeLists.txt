# primshade::image: PFM, OpenEXR, PNG and JPEG files (one format dispatch: format.hpp), and the G-buffer files of SPEC §7.
add_library(primshade_image
  pfm.cpp
  exr.cpp
  png.cpp
  read_image.cpp
  jpeg.cpp
  format.cpp
  plot_raster.cpp
  gbuffer_io.cpp
  gbuffer_read.cpp
  gbuffer_shadows.cpp
  exr_header_check.cpp
  video.cpp
  layered_gbuffer.cpp
)
add_library(primshade::image ALIAS primshade_image)
set_target_properties(primshade_image PROPERTIES EXPORT_NAME image OUTPUT_NAME primshade_image POSITION_INDEPENDENT_CODE ON)
target_include_directories(primshade_image PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(primshade_image PUBLIC primshade_core PRIVATE OpenEXR::OpenEXR TBB::tbb PNG::PNG PkgConfig::STB
                                                            nlohmann_json::nlohmann_json)
primshade_warnings(primshade_image)
install(TARGETS primshade_image EXPORT primshadeTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
