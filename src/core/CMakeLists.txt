# primshade::core: the shading model, style values and files, curves, compositing.
# No GL, no Assimp, no image formats here.
add_library(primshade_core
  error.cpp
  file_io.cpp
  param.cpp
  style.cpp
  style_io.cpp
  frame.cpp
  color.cpp
)
add_library(primshade::core ALIAS primshade_core)
set_target_properties(primshade_core PROPERTIES EXPORT_NAME core OUTPUT_NAME primshade_core POSITION_INDEPENDENT_CODE ON)
target_include_directories(primshade_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(primshade_core PUBLIC cxx_std_20)
target_link_libraries(primshade_core PRIVATE nlohmann_json::nlohmann_json)
primshade_warnings(primshade_core)
install(TARGETS primshade_core EXPORT primshadeTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
