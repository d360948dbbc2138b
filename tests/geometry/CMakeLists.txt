primshade_test(geometry_tests unit SOURCES preprocess_test.cpp shapes_test.cpp import_test.cpp isolate_test.cpp
  appearance_test.cpp gltf_test.cpp closed_test.cpp
  LIBS primshade::geometry PkgConfig::STB nlohmann_json::nlohmann_json)
target_compile_definitions(geometry_tests PRIVATE PRIMSHADE_ASSIMP_MODELS="/usr/share/assimp/models")
target_include_directories(geometry_tests PRIVATE ${PROJECT_SOURCE_DIR})

# Animated scenes against Assimp's own reading of the test files (the oracle links Assimp).
primshade_test(animation_tests unit SOURCES animation_test.cpp LIBS primshade::geometry assimp::assimp)
target_compile_definitions(animation_tests PRIVATE PRIMSHADE_ASSIMP_MODELS="/usr/share/assimp/models")
target_include_directories(animation_tests PRIVATE ${PROJECT_SOURCE_DIR})
