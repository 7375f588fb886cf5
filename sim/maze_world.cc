#include "sim/maze_world.h"

#include <btBulletCollisionCommon.h>

namespace stitchlab::sim {
namespace {

// The agent is a point; a sphere this small makes "overlaps a block" mean "its centre is in".
constexpr double kAgentRadius = 1e-4;

struct AnyContact : btCollisionWorld::ContactResultCallback {
  bool hit = false;
  btScalar addSingleResult(btManifoldPoint& point, const btCollisionObjectWrapper*, int, int,
                           const btCollisionObjectWrapper*, int, int) override {
    if (point.getDistance() < 0) hit = true;
    return 0;
  }
};

}  // namespace

MazeWorld::MazeWorld(const std::vector<std::pair<double, double>>& blocks, double block_side)
    : configuration_(std::make_unique<btDefaultCollisionConfiguration>()),
      dispatcher_(std::make_unique<btCollisionDispatcher>(configuration_.get())),
      broadphase_(std::make_unique<btDbvtBroadphase>()),
      world_(std::make_unique<btCollisionWorld>(dispatcher_.get(), broadphase_.get(),
                                                configuration_.get())),
      block_shape_(
          std::make_unique<btBoxShape>(btVector3(block_side / 2, block_side / 2, block_side / 2))),
      agent_shape_(std::make_unique<btSphereShape>(kAgentRadius)) {
  // Bullet's default collision margin (0.04) would pad every box; blocks are exact squares.
  block_shape_->setMargin(0);
  for (const auto& [x, y] : blocks) {
    auto block = std::make_unique<btCollisionObject>();
    block->setCollisionShape(block_shape_.get());
    block->setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(x, y, 0)));
    block->setCollisionFlags(btCollisionObject::CF_STATIC_OBJECT |
                             btCollisionObject::CF_NO_CONTACT_RESPONSE);
    world_->addCollisionObject(block.get());
    blocks_.push_back(std::move(block));
  }
  agent_ = std::make_unique<btCollisionObject>();
  agent_->setCollisionShape(agent_shape_.get());
  agent_->setCollisionFlags(btCollisionObject::CF_KINEMATIC_OBJECT |
                            btCollisionObject::CF_NO_CONTACT_RESPONSE);
  world_->addCollisionObject(agent_.get());
}

MazeWorld::~MazeWorld() {
  world_->removeCollisionObject(agent_.get());
  for (auto& block : blocks_) world_->removeCollisionObject(block.get());
}

bool MazeWorld::MoveAgent(double x, double y) {
  agent_->setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(x, y, 0)));
  world_->updateSingleAabb(agent_.get());
  AnyContact contact;
  world_->contactTest(agent_.get(), contact);
  return contact.hit;
}

}  // namespace stitchlab::sim
