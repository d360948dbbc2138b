# The primshade command-line tool (primshade-cli): thin; the work is in the libraries. Users
# run `primshade`, a launcher that starts it in its place (launcher.cpp: glibc's huge pages for
# the frame-making commands without the tool starting twice). Target primshade is the
# launcher and builds the tool too.
add_executable(primshade_cli main.cpp args.cpp common.cpp shade_cmd.cpp render_cmd.cpp sequence_cmd.cpp plot_cmd.cpp
  presets_cmd.cpp render_outputs.cpp export_cmd.cpp export_gltf_cmd.cpp submit_cmd.cpp bake_xtoon_cmd.cpp fit_cmd.cpp
  bake_cmd.cpp stop_signals.cpp gl_startup.cpp)
target_include_directories(primshade_cli PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(primshade_cli PRIVATE PRIMSHADE_VERSION="${PROJECT_VERSION}")
target_link_libraries(primshade_cli PRIVATE primshade::core primshade::image primshade::cpu primshade::geometry primshade::render primshade::gl primshade::fit CLI11::CLI11)
set_target_properties(primshade_cli PROPERTIES OUTPUT_NAME primshade-cli)
primshade_warnings(primshade_cli)
add_executable(primshade launcher.cpp)
target_link_options(primshade PRIVATE -Wl,--as-needed)  # the C library only
primshade_warnings(primshade)
add_dependencies(primshade primshade_cli)
install(TARGETS primshade primshade_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
