# libFuzzer targets (docs/QUALITY.md). Built only with PRIMSHADE_BUILD_FUZZERS=ON and clang;
# use the `fuzz` preset (build-fuzz/: clang, ASan + UBSan, -fsanitize=fuzzer-no-link on the
# libraries so libFuzzer sees their coverage). fuzz/run.sh runs them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "PRIMSHADE_BUILD_FUZZERS needs clang (libFuzzer); ${CMAKE_CXX_COMPILER_ID} found: no fuzzers built")
  return()
endif()

# All fuzzers: `cmake --build --preset fuzz` builds this target only.
add_custom_target(primshade_fuzzers)

# primshade_fuzzer(NAME LIBS...): fuzz_NAME from fuzz_NAME.cpp.
function(primshade_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  add_dependencies(primshade_fuzzers fuzz_${name})
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  primshade_warnings(fuzz_${name})
endfunction()

primshade_fuzzer(style primshade::core primshade::cpu)
primshade_fuzzer(pfm primshade::image)
primshade_fuzzer(exr primshade::image)
# The geometry module is optional here until it exists in every checkout.
if(TARGET primshade::geometry)
  primshade_fuzzer(mesh primshade::geometry)
endif()

# The raw Assimp probe (docs/KNOWN_ISSUES.md): built, never run in CI.
if(TARGET assimp::assimp)
  add_executable(probe_assimp probe_assimp.cpp)
  target_link_libraries(probe_assimp PRIVATE assimp::assimp)
  target_compile_options(probe_assimp PRIVATE -fsanitize=fuzzer)
  target_link_options(probe_assimp PRIVATE -fsanitize=fuzzer)
  add_dependencies(primshade_fuzzers probe_assimp)
endif()

# Regression inputs: every file in regressions/<target>/ runs once and must pass
# (ctest --test-dir build-fuzz/fuzz; fuzz/run.sh runs them too).
enable_testing()
foreach(target style pfm exr mesh)
  if(TARGET fuzz_${target} AND IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
    add_test(NAME fuzz_regressions_${target}
      COMMAND fuzz_${target} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
    # Leak detection on, mesh included: its regression inputs are the files that leak
    # inside Assimp when sniffed, and importMesh must keep them away from those loaders.
    set_tests_properties(fuzz_regressions_${target} PROPERTIES LABELS fuzz
      ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1")
  endif()
endforeach()

# Not a fuzzer: writes fuzz/corpus/exr (see fuzz/make_seeds.py for the other corpora).
add_executable(primshade_make_exr_seeds make_exr_seeds.cpp)
target_link_libraries(primshade_make_exr_seeds PRIVATE primshade::image)
primshade_warnings(primshade_make_exr_seeds)
