configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.hpp @ONLY)

# Everything but main(), so the tests link the same scene loader, simulation and output.
add_library(flotsam_app STATIC models/fluid_solver.cpp models/coupling.cpp models/couplings/strong_coupling.cpp models/couplings/projected_coupling.cpp models/couplings/passive_solid_coupling.cpp models/isph_solver.cpp models/wcsph_solver.cpp scene.cpp expression.cpp validation.cpp simulation.cpp health_guards.cpp run_record.cpp output.cpp output_claim.cpp run_size.cpp body_inputs.cpp checkpoint.cpp study.cpp svg_plot.cpp stop_request.cpp)
target_include_directories(flotsam_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/models ${CMAKE_CURRENT_BINARY_DIR}
  ${HDF5_INCLUDE_DIRS})
target_link_libraries(flotsam_app PUBLIC flotsam_fluid flotsam_bodies yaml-cpp fmt::fmt ${HDF5_LIBRARIES} PRIVATE bullet_dep flotsam_warnings)

add_executable(flotsam main.cpp)
target_link_libraries(flotsam PRIVATE flotsam_app CLI11::CLI11 flotsam_warnings)
