#pragma once

#include <memory>
#include <utility>
#include <vector>

class btBoxShape;
class btCollisionConfiguration;
class btCollisionDispatcher;
class btBroadphaseInterface;
class btCollisionWorld;
class btCollisionObject;
class btSphereShape;

namespace stitchlab::sim {

// The mutable Bullet side of one maze rollout: a collision world holding the maze's blocks as
// static boxes and the agent as a small sphere moved kinematically. As in the released maze the
// agent is not pushed back by blocks (it may clip into one for a few steps before it dies), so
// blocks have no contact response: the world answers "is the agent inside a block?".
// One MazeWorld per rollout and thread; not thread-safe. Bullet types stay in maze_world.cc.
class MazeWorld {
 public:
  // `blocks`: centres of square blocks of side `block_side`.
  MazeWorld(const std::vector<std::pair<double, double>>& blocks, double block_side);
  ~MazeWorld();
  MazeWorld(const MazeWorld&) = delete;
  MazeWorld& operator=(const MazeWorld&) = delete;

  // Places the agent at (x, y) and reports whether it overlaps a block.
  bool MoveAgent(double x, double y);

 private:
  std::unique_ptr<btCollisionConfiguration> configuration_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btCollisionWorld> world_;
  std::unique_ptr<btBoxShape> block_shape_;
  std::unique_ptr<btSphereShape> agent_shape_;
  std::vector<std::unique_ptr<btCollisionObject>> blocks_;
  std::unique_ptr<btCollisionObject> agent_;
};

}  // namespace stitchlab::sim
