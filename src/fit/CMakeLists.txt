# primshade::fit: MatCaps baked from styles, and styles fitted to MatCaps (docs/fit.md).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(primshade_fit
  matcap.cpp
  model.cpp
  candidates.cpp
  readings.cpp
  fit.cpp
)
add_library(primshade::fit ALIAS primshade_fit)
set_target_properties(primshade_fit PROPERTIES EXPORT_NAME fit OUTPUT_NAME primshade_fit POSITION_INDEPENDENT_CODE ON)
target_include_directories(primshade_fit PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(primshade_fit PUBLIC primshade_core primshade_image primshade_cpu PRIVATE Eigen3::Eigen TBB::tbb)
primshade_warnings(primshade_fit)
install(TARGETS primshade_fit EXPORT primshadeTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
