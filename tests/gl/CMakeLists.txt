# GL module tests (label "gl"): Mesa's llvmpipe through EGL, no GPU needed.
primshade_test(gl_tests gl
  SOURCES asan_options.cpp gl_test_support.cpp context_test.cpp gbuffer_test.cpp programs_test.cpp shading_test.cpp
          overlay_test.cpp export_test.cpp appearance_test.cpp appearance_shading_test.cpp shadow_test.cpp
          depth_pass_test.cpp written_rect_test.cpp software_coverage_test.cpp
          software_gbuffer_test.cpp
  LIBS primshade::gl primshade::cpu primshade::image primshade::geometry PkgConfig::EPOXY PkgConfig::STB
       nlohmann_json::nlohmann_json)
target_include_directories(gl_tests PRIVATE ${PROJECT_SOURCE_DIR})

# The exported GLSL (export glsl) drawn by a minimal GL program of its own on the G-buffers
# of `primshade render` (foreign meshes from assimp-testmodels), against render's images:
# GLSL 4.50 on the 4.5 core context, GLSL ES 3.00 on an ES 3.0 context from EGL.
primshade_test(gl_export_tests gl
  SOURCES asan_options.cpp gl_test_support.cpp export_harness_test.cpp
  LIBS primshade::gl primshade::cpu primshade::image PkgConfig::EPOXY)
target_include_directories(gl_export_tests PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(gl_export_tests primshade)

# The GLSL each program compiles (includes expanded, the generated prelude and defines
# inserted: gl::detail::shaderText) is validated by glslangValidator inside gl_tests
# (GlPrograms.EveryProgramSourceValidatesWithGlslang and the specialized program's test).
# CI configures with PRIMSHADE_REQUIRE_GLSLANG=ON (scripts/run-tests.sh), so that a missing
# validator is a configure error there instead of tests that silently are not compiled in.
option(PRIMSHADE_REQUIRE_GLSLANG "Fail to configure when glslangValidator (glslang-tools) is missing" OFF)
find_program(PRIMSHADE_GLSLANG_VALIDATOR glslangValidator)
if(PRIMSHADE_GLSLANG_VALIDATOR)
  target_compile_definitions(gl_tests PRIVATE PRIMSHADE_GLSLANG_VALIDATOR="${PRIMSHADE_GLSLANG_VALIDATOR}")
elseif(PRIMSHADE_REQUIRE_GLSLANG)
  message(FATAL_ERROR "glslangValidator not found and PRIMSHADE_REQUIRE_GLSLANG is ON: "
    "install glslang-tools (scripts/install-deps.sh)")
else()
  message(STATUS "glslangValidator not found: GLSL validation tests are not compiled in")
endif()
