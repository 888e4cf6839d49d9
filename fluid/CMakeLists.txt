add_library(flotsam_fluid STATIC
  neighbour_list.cpp
  kernel_pairs.cpp
  pressure_poisson.cpp
  conjugate_gradient.cpp
  symmetric_product.cpp
  two_level_preconditioner.cpp
  coarse_cholesky.cpp
  cholmod_solver.cpp
  isph.cpp
  projection_gain.cpp
  wcsph.cpp
  particle_shifting.cpp
  particle_collisions.cpp
  tank.cpp)
target_include_directories(flotsam_fluid PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flotsam_fluid PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX fmt::fmt
  PRIVATE cholmod_dep flotsam_warnings)
