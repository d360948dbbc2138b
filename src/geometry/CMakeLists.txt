# primshade::geometry: mesh import (Assimp, private), normals, tangents, curvature and
# procedural shapes. No GL here; public headers include neither Assimp nor TBB. Textures of
# materials are decoded with stb_image (Debian's libstb) in the import child.
add_library(primshade_geometry
  mesh.cpp
  topology.cpp
  closed.cpp
  normals.cpp
  curvature.cpp
  tangents.cpp
  preprocess.cpp
  header_check.cpp
  import.cpp
  isolate.cpp
  shapes.cpp
  animation.cpp
  scene_import.cpp
  materials.cpp
  gltf_write.cpp
)
add_library(primshade::geometry ALIAS primshade_geometry)
set_target_properties(primshade_geometry PROPERTIES EXPORT_NAME geometry OUTPUT_NAME primshade_geometry
  POSITION_INDEPENDENT_CODE ON)
target_link_libraries(primshade_geometry PUBLIC primshade_core PRIVATE assimp::assimp TBB::tbb PkgConfig::STB)
primshade_warnings(primshade_geometry)
install(TARGETS primshade_geometry EXPORT primshadeTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
