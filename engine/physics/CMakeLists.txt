# Physics: Bullet's dynamics world (double precision) settling released objects. Bullet's
# headers and definitions stay in this folder: linked PRIVATE.
olp_library(olp_physics olp::physics
  SOURCES physics.cpp settler.cpp world.cpp
  DEPS olp::path olp::cell olp::geometry olp::robot olp::contact)
target_link_libraries(olp_physics PRIVATE olp_bullet BulletDynamics-float64 BulletCollision-float64
                      LinearMath-float64)
