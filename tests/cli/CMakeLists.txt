primshade_test(cli_tests cli SOURCES cli_test.cpp cli_plot_test.cpp cli_output_test.cpp cli_formats_test.cpp
  cli_export_test.cpp cli_export_gltf_test.cpp cli_materials_test.cpp cli_shade_bands_test.cpp cli_shade_read_test.cpp
  cli_launcher_test.cpp
  LIBS primshade::core primshade::image primshade::cpu OpenEXR::OpenEXR PkgConfig::STB)
target_include_directories(cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(cli_tests primshade)

# render needs a GL context: its own program with the render label (ASan runs it with
# detect_leaks=0, as Mesa leaks at unload).
primshade_test(cli_render_tests render SOURCES cli_render_test.cpp cli_render_output_test.cpp cli_band_test.cpp
  cli_messages_test.cpp cli_render_formats_test.cpp cli_assets_test.cpp cli_shadows_test.cpp cli_lines_test.cpp
  LIBS primshade::image OpenEXR::OpenEXR PkgConfig::STB)
target_include_directories(cli_render_tests PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(cli_render_tests primshade)

# render --frames: sequences, videos (ffmpeg), interrupts; shards, --skip-existing and submit slurm
# without a cluster (cli_farm_test.cpp; the real cluster: tests/farm).
primshade_test(cli_sequence_tests render SOURCES cli_sequence_test.cpp cli_farm_test.cpp)
target_include_directories(cli_sequence_tests PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(cli_sequence_tests primshade)

# shade on a layered EXR (Blender's passes): --world-to-camera, --channel (docs/blender.md).
primshade_test(cli_layered_tests cli SOURCES cli_layered_test.cpp LIBS OpenEXR::OpenEXR)
target_include_directories(cli_layered_tests PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(cli_layered_tests primshade)
