primshade_test(render_tests render SOURCES render_test.cpp golden_test.cpp view_test.cpp view_orbit_test.cpp coverage_test.cpp
  crop_test.cpp
  band_test.cpp LIBS primshade::render primshade::geometry primshade::gl PkgConfig::STB PkgConfig::EPOXY)
target_include_directories(render_tests PRIVATE ${PROJECT_SOURCE_DIR})
primshade_test(sequence_tests unit SOURCES sequence_test.cpp LIBS primshade::render)
# Every preset against its small golden image (tests/data/golden/presets).
primshade_test(preset_golden_tests render SOURCES preset_golden_test.cpp LIBS primshade::render primshade::geometry primshade::cpu PkgConfig::STB)
# render::SceneSource, the scene loader of every front-end (no GL context).
primshade_test(scene_source_tests unit SOURCES scene_source_test.cpp LIBS primshade::render primshade::geometry)
# Ink lines (SPEC §6b) through the pipeline: the cube's visible and hidden edges, GL and CPU
# shading, bands, the line AOV, the duck turntable's flicker.
primshade_test(lines_render_tests render SOURCES lines_render_test.cpp LIBS primshade::render primshade::geometry primshade::cpu)
