# GL module tests (label "gl"): Mesa's llvmpipe through EGL, no GPU needed.
primshade_test(gl_tests gl
  SOURCES asan_options.cpp gl_test_support.cpp context_test.cpp gbuffer_test.cpp programs_test.cpp shading_test.cpp
          overlay_test.cpp
  LIBS primshade::gl primshade::cpu primshade::image PkgConfig::EPOXY)
target_include_directories(gl_tests PRIVATE ${PROJECT_SOURCE_DIR})

# The GLSL each program compiles (includes expanded), validated by glslangValidator.
# CI configures with PRIMSHADE_REQUIRE_GLSLANG=ON (scripts/run-tests.sh), so that a missing
# validator is a configure error there instead of tests that silently are not added.
option(PRIMSHADE_REQUIRE_GLSLANG "Fail to configure when glslangValidator (glslang-tools) is missing" OFF)
find_program(PRIMSHADE_GLSLANG_VALIDATOR glslangValidator)
if(PRIMSHADE_GLSLANG_VALIDATOR)
  target_compile_definitions(gl_tests PRIVATE PRIMSHADE_GLSLANG_VALIDATOR="${PRIMSHADE_GLSLANG_VALIDATOR}")
  set(stages
    "gbuffer.vert.glsl|vert|"
    "gbuffer.frag.glsl|frag|"
    "fullscreen.vert.glsl|vert|"
    "screen_curvature.frag.glsl|frag|"
    "shade.frag.glsl|frag|"
    "display.frag.glsl|frag|"
    "coverage.frag.glsl|frag|"
    "coverage_fill.frag.glsl|frag|"
    "gbuffer.frag.glsl|frag|-DPRIMSHADE_COVERAGE=1|_coverage"
    "shade.frag.glsl|frag|-DPRIMSHADE_SMOOTH=1|_smooth"
    "shade.frag.glsl|frag|-DPRIMSHADE_STORAGE_BUFFERS=1|_storage"
    "shade.frag.glsl|frag|-DPRIMSHADE_STORAGE_BUFFERS=1 -DPRIMSHADE_SMOOTH=1|_storage_smooth")
  # The specialized program (the frame as constants) is validated by gl_tests
  # (GlPrograms.SpecializedSourceValidatesWithGlslang), which generates its source.
  foreach(entry IN LISTS stages)
    string(REPLACE "|" ";" parts "${entry}")
    list(GET parts 0 file)
    list(GET parts 1 stage)
    list(LENGTH parts n)
    set(defines "")
    set(suffix "")
    if(n GREATER 3)
      list(GET parts 2 define_text)
      separate_arguments(defines UNIX_COMMAND "-l ${define_text}")  # -D needs -l (link)
      list(GET parts 3 suffix)
    endif()
    add_test(NAME glsl_validate_${file}${suffix}
      COMMAND ${PRIMSHADE_GLSLANG_VALIDATOR} -S ${stage} ${defines} ${PRIMSHADE_EXPANDED_SHADER_DIR}/${file})
    set_tests_properties(glsl_validate_${file}${suffix} PROPERTIES LABELS gl)
  endforeach()
elseif(PRIMSHADE_REQUIRE_GLSLANG)
  message(FATAL_ERROR "glslangValidator not found and PRIMSHADE_REQUIRE_GLSLANG is ON: "
    "install glslang-tools (scripts/install-deps.sh)")
else()
  message(STATUS "glslangValidator not found: GLSL validation tests are not added")
endif()
