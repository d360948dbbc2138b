primshade_test(fit_tests unit SOURCES fit_test.cpp LIBS primshade::fit)
target_include_directories(fit_tests PRIVATE ${PROJECT_SOURCE_DIR})
# (the glow lobe's start is tested on the fit's internal samples, src/fit/model.hpp: Eigen)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
target_link_libraries(fit_tests PRIVATE Eigen3::Eigen)
# The CLI's fit and bake matcap end to end.
primshade_test(fit_cli_tests cli SOURCES fit_cli_test.cpp LIBS primshade::image primshade::core)
target_include_directories(fit_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(fit_cli_tests primshade)
