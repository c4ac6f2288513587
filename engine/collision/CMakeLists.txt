# Collision: Bullet's broadphase and FCL's exact distances behind one interface. Neither
# library's headers or definitions leave this folder: both are linked PRIVATE.
find_package(fcl REQUIRED)

olp_library(olp_collision olp::collision
  SOURCES distance.cpp model.cpp world.cpp
  DEPS olp::cell olp::geometry olp::robot)
target_link_libraries(olp_collision PRIVATE fcl olp_bullet BulletCollision-float64
                      LinearMath-float64)

# The tests check FCL's distances against Bullet's own GJK/EPA, so they alone may see Bullet
# (double precision) too; nothing in the engine links this.
add_library(olp_collision_bullet_reference INTERFACE)
add_library(olp::collision_bullet_reference ALIAS olp_collision_bullet_reference)
target_link_libraries(olp_collision_bullet_reference INTERFACE olp_bullet BulletCollision-float64
                      LinearMath-float64)
