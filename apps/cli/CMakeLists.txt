# The primshade command-line tool: thin; the work is in the libraries.
add_executable(primshade main.cpp args.cpp common.cpp shade_cmd.cpp render_cmd.cpp sequence_cmd.cpp plot_cmd.cpp
  presets_cmd.cpp render_outputs.cpp export_cmd.cpp export_gltf_cmd.cpp submit_cmd.cpp bake_xtoon_cmd.cpp fit_cmd.cpp
  bake_cmd.cpp stop_signals.cpp gl_startup.cpp)
target_include_directories(primshade PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(primshade PRIVATE PRIMSHADE_VERSION="${PROJECT_VERSION}")
target_link_libraries(primshade PRIVATE primshade::core primshade::image primshade::cpu primshade::geometry primshade::render primshade::gl primshade::fit CLI11::CLI11)
primshade_warnings(primshade)
install(TARGETS primshade RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
