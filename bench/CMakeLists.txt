# Benchmarks (not tests): see docs/PERFORMANCE.md for how to run them and the figures.
add_executable(primshade_bench shade_bench.cpp)
target_include_directories(primshade_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(primshade_bench PRIVATE PRIMSHADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(primshade_bench PRIVATE primshade::cpu benchmark::benchmark)

# The straightforward scalar version, built as the issue defines it: -O2, one thread.
add_executable(primshade_scalar_baseline scalar_baseline.cpp)
target_compile_options(primshade_scalar_baseline PRIVATE -O2)
target_link_libraries(primshade_scalar_baseline PRIVATE primshade::core)

add_executable(primshade_make_gbuffer make_gbuffer.cpp)
target_include_directories(primshade_make_gbuffer PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(primshade_make_gbuffer PRIVATE primshade::image)

# Geometry: prepareMesh on ~250k triangles and importMesh on real files.
add_executable(primshade_geometry_bench geometry_bench.cpp)
target_link_libraries(primshade_geometry_bench PRIVATE primshade::geometry benchmark::benchmark)

# The GL module (shading pass, G-buffer pass, read-backs, compilation) on the headless context.
add_executable(primshade_gl_bench gl_bench.cpp)
target_include_directories(primshade_gl_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(primshade_gl_bench PRIVATE PRIMSHADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(primshade_gl_bench PRIVATE primshade::gl benchmark::benchmark)

# Sequences: a frame of `render --frames` against one shading pass plus the PNG encode.
add_executable(primshade_sequence_bench sequence_bench.cpp)
target_compile_definitions(primshade_sequence_bench PRIVATE PRIMSHADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(primshade_sequence_bench PRIVATE primshade::render primshade::geometry benchmark::benchmark)

# The editor's view tools: BADF grids and the sci mode's inspection image.
add_executable(primshade_editor_bench editor_bench.cpp)
target_link_libraries(primshade_editor_bench PRIVATE primshade::editor benchmark::benchmark)

# Ink lines at 1080p on the duck: a style without lines against one with (docs/PERFORMANCE.md, "Ink lines").
add_executable(primshade_lines_bench lines_bench.cpp)
target_link_libraries(primshade_lines_bench PRIVATE primshade::render primshade::lines primshade::geometry benchmark::benchmark)

# Cast shadows at 1080p: frames without and with 1, 2 and 3 casting layers, interleaved (docs/PERFORMANCE.md, "Cast shadows").
add_executable(primshade_shadow_bench shadow_bench.cpp)
target_link_libraries(primshade_shadow_bench PRIVATE primshade::render primshade::gl primshade::geometry benchmark::benchmark)
