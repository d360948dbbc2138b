# primshade::cpu: shading G-buffers on the CPU (SIMD engine and scalar reference).
add_library(primshade_cpu
  shade.cpp
  kernel_geometry.cpp
  kernel_bands.cpp
  kernel_encode.cpp
  analytic_gbuffer.cpp
  xtoon.cpp
)
add_library(primshade::cpu ALIAS primshade_cpu)
set_target_properties(primshade_cpu PROPERTIES EXPORT_NAME cpu OUTPUT_NAME primshade_cpu POSITION_INDEPENDENT_CODE ON)
target_include_directories(primshade_cpu PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(primshade_cpu PUBLIC primshade_core primshade_image PRIVATE hwy::hwy TBB::tbb)
primshade_warnings(primshade_cpu)
install(TARGETS primshade_cpu EXPORT primshadeTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
