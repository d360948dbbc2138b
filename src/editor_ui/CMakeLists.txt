# primshade::editor_ui: the editor's Dear ImGui panels. Static, and linked with Debian's
# static libimgui (with its GLFW and OpenGL 3 backends) into the host, so that a process
# has exactly one ImGui context.
add_library(primshade_editor_ui STATIC
  editor_ui.cpp layer_list.cpp profile_tab.cpp color_tab.cpp light_tab.cpp style_tab.cpp lines_tab.cpp view_panel.cpp
  tools.cpp timeline.cpp curves.cpp menus.cpp dialogs.cpp import_matcap.cpp shape_info.cpp camera_window.cpp widgets.cpp
  material_list.cpp window_painter.cpp)
add_library(primshade::editor_ui ALIAS primshade_editor_ui)
set_target_properties(primshade_editor_ui PROPERTIES EXPORT_NAME editor_ui OUTPUT_NAME primshade_editor_ui POSITION_INDEPENDENT_CODE ON)
target_link_libraries(primshade_editor_ui PUBLIC primshade_editor primshade_render primshade_gl PkgConfig::IMGUI)
primshade_warnings(primshade_editor_ui)
