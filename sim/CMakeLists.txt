# The tasks of the study in Bullet, their demonstrators and controllers, and their renders.
# Knows nothing of gRPC, SQLite or LibTorch.
find_package(Bullet REQUIRED)

add_library(stitchlab_sim
  block_stack.cc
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
target_link_libraries(stitchlab_sim PUBLIC stitchlab_common BulletDynamics BulletCollision LinearMath
  stitchlab_render
  absl::status absl::statusor absl::strings)
