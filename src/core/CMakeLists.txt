# primshade::core: the shading model, style values and files, curves, compositing.
# No GL, no Assimp, no image formats here.
add_library(primshade_core
  error.cpp
  file_io.cpp
  param.cpp
  style.cpp
  strict_json.cpp
  style_read.cpp
  style_read_light.cpp
  style_schema.cpp
  style_write.cpp
  frame.cpp
  color.cpp
  math.cpp
  camera.cpp
  anchor.cpp
  presets.cpp
  profile_plot.cpp
  memory.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/preset_table.cpp
)

# The preset styles, embedded: regenerated whenever a styles/*.json changes.
file(GLOB PRIMSHADE_PRESET_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/styles/*.json)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/preset_table.cpp
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/preset_table.cpp
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedPresets.cmake
  DEPENDS ${PRIMSHADE_PRESET_FILES} ${PROJECT_SOURCE_DIR}/cmake/EmbedPresets.cmake
  COMMENT "Embedding preset styles")
add_library(primshade::core ALIAS primshade_core)
set_target_properties(primshade_core PROPERTIES EXPORT_NAME core OUTPUT_NAME primshade_core POSITION_INDEPENDENT_CODE ON)
target_include_directories(primshade_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(primshade_core PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_features(primshade_core PUBLIC cxx_std_20)
target_link_libraries(primshade_core PRIVATE nlohmann_json::nlohmann_json)
primshade_warnings(primshade_core)
install(TARGETS primshade_core EXPORT primshadeTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
