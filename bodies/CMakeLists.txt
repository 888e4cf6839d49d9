# Debian's libbullet-dev ships a double-precision build whose CMake config holds relative paths:
# use the libraries directly.
find_path(BULLET_INCLUDE_DIR btBulletDynamicsCommon.h PATH_SUFFIXES bullet REQUIRED)
foreach(lib LinearMath BulletCollision BulletDynamics)
  find_library(BULLET_${lib} ${lib}-float64 REQUIRED)
  list(APPEND BULLET_LIBS ${BULLET_${lib}})
endforeach()
add_library(bullet_dep INTERFACE)
target_include_directories(bullet_dep SYSTEM INTERFACE ${BULLET_INCLUDE_DIR})
target_compile_definitions(bullet_dep INTERFACE BT_USE_DOUBLE_PRECISION)
# BulletDynamics depends on BulletCollision, which depends on LinearMath: link in that order
target_link_libraries(bullet_dep INTERFACE ${BULLET_BulletDynamics} ${BULLET_BulletCollision} ${BULLET_LinearMath})

add_library(flotsam_bodies STATIC body_shape.cpp shapes/shape.cpp shapes/box.cpp shapes/sphere.cpp shapes/cylinder.cpp shapes/container.cpp shapes/mesh.cpp triangle_mesh.cpp bullet_world.cpp passive_solid.cpp interface_quasi_newton.cpp rigid_bodies.cpp overlaps.cpp)
target_include_directories(flotsam_bodies PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/shapes)
target_link_libraries(flotsam_bodies PUBLIC flotsam_fluid PRIVATE bullet_dep flotsam_warnings fmt::fmt)
