# The tasks of the study in Bullet, their demonstrators and controllers, and the novelty metrics.
# Knows nothing of gRPC, SQLite or LibTorch.
find_package(Bullet REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_library(stitchlab_metrics
  confidence.cc
  metrics.cc
  primitive_set.cc
)
target_link_libraries(stitchlab_metrics PUBLIC absl::status absl::statusor absl::strings)

add_library(stitchlab_sim
  block_stack.cc
  cairo_png.cc
  didactic.cc
  gripper_world.cc
  lights.cc
  manipulation_task.cc
  maze.cc
  maze_gc.cc
  maze_render.cc
  maze_world.cc
  rollout_figure.cc
  scene_render.cc
  well_plate.cc
)
target_include_directories(stitchlab_sim PUBLIC ${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR})
target_link_libraries(stitchlab_sim PUBLIC stitchlab_metrics BulletDynamics BulletCollision LinearMath
  PkgConfig::CAIRO
  absl::status absl::statusor absl::strings)
