# Physics: Bullet's dynamics world (double precision) settling released objects. Bullet's
# headers and definitions stay in this folder: linked PRIVATE.
include(/usr/lib/x86_64-linux-gnu/cmake/bullet/BulletConfig-float64.cmake)

olp_library(olp_physics olp::physics
  SOURCES physics.cpp
  DEPS olp::path olp::cell olp::geometry olp::robot olp::expected)
target_link_libraries(olp_physics PRIVATE BulletDynamics-float64 BulletCollision-float64
                      LinearMath-float64)
target_compile_definitions(olp_physics PRIVATE ${BULLET_DEFINITIONS})
target_include_directories(olp_physics SYSTEM PRIVATE /usr/include/bullet)
