# primshade::gl: EGL headless contexts, the G-buffer and screen-curvature passes and the
# GLSL shading pass. The only module that includes GL; GL, EGL and epoxy stay private.

set(PRIMSHADE_SHADER_DIR ${PROJECT_SOURCE_DIR}/src/shaders)
# Programs' stage files (embedded); the #include'd files are expanded into them.
set(PRIMSHADE_SHADERS
  gbuffer.vert.glsl
  gbuffer.frag.glsl
  fullscreen.vert.glsl
  screen_curvature.frag.glsl
  shade.frag.glsl
  display.frag.glsl
  coverage.frag.glsl
  coverage_fill.frag.glsl
  rim_points.vert.glsl
  view_depth.frag.glsl
  export.glsl
  shadow_depth.vert.glsl
  shadow_depth.frag.glsl
  shadow_resolve.frag.glsl
)
set(PRIMSHADE_SHADER_INCLUDES packing.glsl shading.glsl shadow_lookup.glsl)
set(PRIMSHADE_EXPANDED_SHADER_DIR ${CMAKE_CURRENT_BINARY_DIR}/shaders CACHE INTERNAL
  "Expanded GLSL sources (what the programs compile), for glslangValidator")

set(shader_files "")
foreach(f IN LISTS PRIMSHADE_SHADERS PRIMSHADE_SHADER_INCLUDES)
  list(APPEND shader_files ${PRIMSHADE_SHADER_DIR}/${f})
endforeach()
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/shaders_embedded.cpp
  COMMAND ${CMAKE_COMMAND} -DSHADER_DIR=${PRIMSHADE_SHADER_DIR} "-DSHADERS=${PRIMSHADE_SHADERS}"
          -DOUT_CPP=${CMAKE_CURRENT_BINARY_DIR}/shaders_embedded.cpp
          -DEXPANDED_DIR=${PRIMSHADE_EXPANDED_SHADER_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${shader_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding GLSL shaders"
  VERBATIM)

add_library(primshade_gl
  context.cpp
  programs.cpp
  prelude.cpp
  renderer.cpp
  renderer_shading.cpp
  appearance.cpp
  gbuffer_pack.cpp
  shadow_pass.cpp
  view_math.cpp
  depth_pass.cpp
  coverage_pass.cpp
  software_coverage.cpp
  software_gbuffer.cpp
  window.cpp
  window_present.cpp
  overlay.cpp
  export.cpp
  export_json.cpp
  export_text.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/shaders_embedded.cpp
)
add_library(primshade::gl ALIAS primshade_gl)
set_target_properties(primshade_gl PROPERTIES EXPORT_NAME gl OUTPUT_NAME primshade_gl POSITION_INDEPENDENT_CODE ON)
target_include_directories(primshade_gl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(primshade_gl PUBLIC primshade_core primshade_image primshade_geometry PRIVATE PkgConfig::EPOXY OpenGL::EGL TBB::tbb nlohmann_json::nlohmann_json)
primshade_warnings(primshade_gl)
install(TARGETS primshade_gl EXPORT primshadeTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# The CPU coverage and G-buffer reproduce llvmpipe's float vertex stage and window positions
# operation by operation: no fused multiply-adds there.
set_source_files_properties(software_coverage.cpp software_gbuffer.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
