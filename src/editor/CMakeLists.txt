# primshade::editor: the editor's document, commands and undo stack (no window code).
add_library(primshade_editor document.cpp commands.cpp camera_control.cpp scene.cpp undo.cpp export.cpp shape_info.cpp snap.cpp timeline.cpp keys.cpp badf.cpp inspect.cpp
  gizmo.cpp folder.cpp command_line.cpp matcap_import.cpp materials.cpp)
add_library(primshade::editor ALIAS primshade_editor)
set_target_properties(primshade_editor PROPERTIES EXPORT_NAME editor OUTPUT_NAME primshade_editor POSITION_INDEPENDENT_CODE ON)
target_link_libraries(primshade_editor PUBLIC primshade_core primshade_geometry primshade_render primshade_fit)
primshade_warnings(primshade_editor)
install(TARGETS primshade_editor EXPORT primshadeTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
