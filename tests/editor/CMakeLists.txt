# The editor's document, commands and undo stack (no window): label "unit".
primshade_test(editor_tests unit SOURCES document_test.cpp commands_test.cpp interaction_test.cpp camera_control_test.cpp file_handling_test.cpp timeline_keys_test.cpp badf_test.cpp inspect_test.cpp
  scene_test.cpp matcap_import_test.cpp materials_test.cpp LIBS primshade::editor PkgConfig::STB)
# The editor's export against `primshade render` (a headless GL context): label "render".
primshade_test(editor_export_tests render SOURCES export_test.cpp scene_export_test.cpp ../gl/asan_options.cpp
  LIBS primshade::editor PkgConfig::STB)
