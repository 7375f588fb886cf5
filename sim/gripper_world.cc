#include "sim/gripper_world.h"

#include <BulletDynamics/ConstraintSolver/btFixedConstraint.h>
#include <BulletDynamics/ConstraintSolver/btGeneric6DofSpring2Constraint.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>

namespace stitchlab::sim {
namespace {

// Finger boxes: thickness along x (the closing axis), width along y, height along z, centred
// on the gripper's z. min_z in GripperLimits keeps their bottoms above the table.
constexpr double kFingerThickness = 0.008;
constexpr double kFingerWidth = 0.02;
constexpr double kFingerHeight = 0.03;
constexpr double kCubeMass = 0.05;
constexpr double kCapMass = 0.02;
constexpr double kFriction = 0.9;
// A cube counts as between the fingers when its centre is within this much of the gripper's
// point along y and z, and its faces within the gap along x (with this slack).
constexpr double kGraspSlack = 0.003;
// Closing to within this of a cube's side grips it (plans carry gaps as floats).
constexpr double kGraspTolerance = 0.001;
// Opening the fingers this far past a held cube's side releases it; the fingers collide with it
// again once this far past (so that opening does not knock it).
constexpr double kReleaseMargin = 0.002;
constexpr double kSeparation = 0.006;
// Error reduction of the grasp constraint (Bullet's default, 0.2, lets a held cube sag).
constexpr double kGraspErp = 0.8;
// Spring-loaded caps: stiffness (N/m) and damping (N·s/m) of their vertical spring, which pushes
// them up against their rest position.
constexpr double kCapStiffness = 200;
constexpr double kCapDamping = 2;
constexpr double kCapPreload = 0.004;
// A cap at rest with no finger within this distance (x or y) is parked asleep, out of the
// simulation, until a finger comes near: Bullet never lets a sprung cap fall asleep by itself.
constexpr double kCapWake = 0.05;

btTransform At(double x, double y, double z) {
  return btTransform(btQuaternion::getIdentity(), btVector3(x, y, z));
}

double RestZ(const ManipulationScene& scene) {
  return scene.panel_top + scene.button_travel + scene.button_height / 2;
}

GripperState Clamp(const GripperLimits& limits, GripperState s) {
  s.x = std::clamp(s.x, limits.min_x, limits.max_x);
  s.y = std::clamp(s.y, limits.min_y, limits.max_y);
  s.z = std::clamp(s.z, limits.min_z, limits.max_z);
  s.opening = std::clamp(s.opening, 0.0, limits.max_opening);
  return s;
}

}  // namespace

GripperWorld::GripperWorld(const ManipulationScene& scene, const GripperState& start)
    : scene_(scene),
      gripper_(Clamp(scene.gripper, start)),
      lights_(scene.buttons.size(), false),
      configuration_(std::make_unique<btDefaultCollisionConfiguration>()),
      dispatcher_(std::make_unique<btCollisionDispatcher>(configuration_.get())),
      broadphase_(std::make_unique<btDbvtBroadphase>()),
      solver_(std::make_unique<btSequentialImpulseConstraintSolver>()) {
  world_ = std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                     solver_.get(), configuration_.get());
  world_->setGravity(btVector3(0, 0, -9.81));
  world_->getSolverInfo().m_numIterations = 10;

  auto add_body = [&](btCollisionShape* shape, double mass, const btTransform& pose, int group,
                      int mask) {
    btVector3 inertia(0, 0, 0);
    if (mass > 0) shape->calculateLocalInertia(mass, inertia);
    motion_states_.push_back(std::make_unique<btDefaultMotionState>(pose));
    btRigidBody::btRigidBodyConstructionInfo info(mass, motion_states_.back().get(), shape,
                                                  inertia);
    info.m_friction = kFriction;
    auto body = std::make_unique<btRigidBody>(info);
    body->setActivationState(DISABLE_DEACTIVATION);
    world_->addRigidBody(body.get(), group, mask);
    bodies_.push_back(std::move(body));
    return bodies_.back().get();
  };
  auto make_kinematic = [](btRigidBody* body) {
    body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  };

  // Who collides with whom: cubes with everything; the table and slabs with cubes; caps (held
  // by their springs) with cubes and fingers; fingers (placed kinematically) with cubes and caps.
  // Pairs nobody needs cost most of the time otherwise (Bullet pads every box's bounds by 2 cm,
  // so neighbouring caps would always be tested).
  constexpr int kStatic = btBroadphaseProxy::StaticFilter;
  constexpr int kMoving = btBroadphaseProxy::DefaultFilter;
  constexpr int kKinematic = btBroadphaseProxy::KinematicFilter;
  constexpr int kCap = 64;  // the first group Bullet leaves free.
  constexpr int kAll = btBroadphaseProxy::AllFilter;
  shapes_.push_back(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0));
  add_body(shapes_.back().get(), 0, At(0, 0, 0), kStatic, kMoving);
  for (const SlabSpec& slab : scene.slabs) {
    shapes_.push_back(
        std::make_unique<btBoxShape>(btVector3(slab.half_x, slab.half_y, slab.height / 2)));
    add_body(shapes_.back().get(), 0, At(slab.x, slab.y, slab.height / 2), kStatic, kMoving);
  }
  for (const CubeSpec& cube : scene.cubes) {
    const double h = cube.side / 2;
    shapes_.push_back(std::make_unique<btBoxShape>(btVector3(h, h, h)));
    btRigidBody* body =
        add_body(shapes_.back().get(), kCubeMass, At(cube.x, cube.y, cube.z), kMoving, kAll);
    body->setDamping(0.05, 0.05);
    cubes_.push_back(body);
  }
  if (!scene.buttons.empty()) {
    shapes_.push_back(std::make_unique<btBoxShape>(
        btVector3(scene.button_side / 2, scene.button_side / 2, scene.button_height / 2)));
    btCollisionShape* cap_shape = shapes_.back().get();
    // The springs' fixed end. Not Bullet's shared btTypedConstraint::getFixedBody(): the solver
    // writes to the bodies it solves, and worlds run on several threads at once.
    btRigidBody* anchor = add_body(shapes_.front().get(), 0, At(0, 0, 0), 0, 0);
    for (const ButtonSpec& button : scene.buttons) {
      btRigidBody* cap = add_body(cap_shape, kCapMass, At(button.x, button.y, RestZ(scene)), kCap,
                                  kMoving | kKinematic);
      // Only vertical travel, between pressed (−travel) and rest (0), sprung toward rest.
      auto spring = std::make_unique<btGeneric6DofSpring2Constraint>(
          *anchor, *cap, cap->getWorldTransform(), btTransform::getIdentity());
      spring->setLinearLowerLimit(btVector3(0, 0, -scene.button_travel));
      spring->setLinearUpperLimit(btVector3(0, 0, 0));
      spring->setAngularLowerLimit(btVector3(0, 0, 0));
      spring->setAngularUpperLimit(btVector3(0, 0, 0));
      spring->enableSpring(2, true);
      spring->setStiffness(2, kCapStiffness);
      spring->setDamping(2, kCapDamping);
      spring->setEquilibriumPoint(2, kCapPreload);
      world_->addConstraint(spring.get(), true);
      springs_.push_back(std::move(spring));
      buttons_.push_back(cap);
    }
  }
  shapes_.push_back(std::make_unique<btBoxShape>(
      btVector3(kFingerThickness / 2, kFingerWidth / 2, kFingerHeight / 2)));
  left_finger_ = add_body(shapes_.back().get(), 0, At(0, 0, 0), kKinematic, kMoving | kCap);
  right_finger_ = add_body(shapes_.back().get(), 0, At(0, 0, 0), kKinematic, kMoving | kCap);
  make_kinematic(left_finger_);
  make_kinematic(right_finger_);
  shapes_.push_back(std::make_unique<btSphereShape>(0.001));
  hand_ = add_body(shapes_.back().get(), 0, At(0, 0, 0), 0, 0);
  make_kinematic(hand_);
  PlaceFingers(gripper_);
}

GripperWorld::~GripperWorld() {
  if (grasp_) world_->removeConstraint(grasp_.get());
  for (auto& spring : springs_) world_->removeConstraint(spring.get());
  for (auto& body : bodies_) world_->removeRigidBody(body.get());
}

void GripperWorld::PlaceFingers(const GripperState& s) {
  const double offset = s.opening / 2 + kFingerThickness / 2;
  auto place = [](btRigidBody* body, const btTransform& pose) {
    body->getMotionState()->setWorldTransform(pose);
    body->setWorldTransform(pose);
  };
  place(left_finger_, At(s.x - offset, s.y, s.z));
  place(right_finger_, At(s.x + offset, s.y, s.z));
  place(hand_, At(s.x, s.y, s.z));
}

void GripperWorld::Step(const GripperState& requested) {
  GripperState target = Clamp(scene_.gripper, requested);
  const GripperState start = gripper_;
  if (held_ >= 0) {
    const double side = scene_.cubes[held_].side;
    if (target.opening > side + kReleaseMargin) {
      Release();
    } else {
      target.opening = side;
    }
  }
  // Closing on a cube between the fingers stops at its side; the grasp forms after the step.
  int closing_on = -1;
  if (held_ < 0 && target.opening < start.opening) {
    for (int i = 0; i < cube_count(); ++i) {
      const CubePose pose = cube(i);
      const double side = scene_.cubes[i].side;
      if (std::abs(pose.y - start.y) <= side / 2 && std::abs(pose.z - start.z) <= side / 2 &&
          std::abs(pose.x - start.x) + side / 2 <= start.opening / 2 + kGraspSlack &&
          target.opening <= side + kGraspTolerance) {
        target.opening = side;
        closing_on = i;
        break;
      }
    }
  }
  ParkIdleCaps(start, target);
  const double h = kControlPeriod / kSubsteps;
  for (int s = 1; s <= kSubsteps; ++s) {
    const double a = static_cast<double>(s) / kSubsteps;
    GripperState at;
    at.x = start.x + a * (target.x - start.x);
    at.y = start.y + a * (target.y - start.y);
    at.z = start.z + a * (target.z - start.z);
    at.opening = start.opening + a * (target.opening - start.opening);
    PlaceFingers(at);
    world_->stepSimulation(h, 0, h);
    LatchLights();
  }
  gripper_ = target;
  SeparateFromReleased();
  if (closing_on >= 0) {
    held_ = closing_on;
    Grasp();
  }
}

void GripperWorld::Grasp() {
  btRigidBody* cube = cubes_[held_];
  const btTransform in_hand = hand_->getWorldTransform().inverse() * cube->getWorldTransform();
  grasp_ = std::make_unique<btFixedConstraint>(*cube, *hand_, btTransform::getIdentity(), in_hand);
  // A stiff grasp: the held cube neither sags nor swings noticeably in the fingers.
  for (int axis = 0; axis < 6; ++axis) {
    grasp_->setParam(BT_CONSTRAINT_STOP_ERP, kGraspErp, axis);
    grasp_->setParam(BT_CONSTRAINT_STOP_CFM, 0, axis);
  }
  world_->addConstraint(grasp_.get(), true);
  released_ = -1;
  // The fingers rest on the held cube's faces: no contacts between them while it is held.
  cube->setIgnoreCollisionCheck(left_finger_, true);
  cube->setIgnoreCollisionCheck(right_finger_, true);
  world_->getBroadphase()->getOverlappingPairCache()->cleanProxyFromPairs(
      cube->getBroadphaseHandle(), dispatcher_.get());
}

void GripperWorld::Release() {
  btRigidBody* cube = cubes_[held_];
  world_->removeConstraint(grasp_.get());
  grasp_.reset();
  cube->setLinearVelocity(hand_->getLinearVelocity());
  cube->setAngularVelocity(btVector3(0, 0, 0));
  released_ = held_;
  held_ = -1;
}

void GripperWorld::SeparateFromReleased() {
  if (released_ < 0 || gripper_.opening < scene_.cubes[released_].side + kSeparation) return;
  btRigidBody* cube = cubes_[released_];
  cube->setIgnoreCollisionCheck(left_finger_, false);
  cube->setIgnoreCollisionCheck(right_finger_, false);
  world_->getBroadphase()->getOverlappingPairCache()->cleanProxyFromPairs(
      cube->getBroadphaseHandle(), dispatcher_.get());
  released_ = -1;
}

void GripperWorld::ParkIdleCaps(const GripperState& from, const GripperState& to) {
  for (int i = 0; i < button_count(); ++i) {
    btRigidBody* cap = buttons_[i];
    const btVector3& at = cap->getWorldTransform().getOrigin();
    const bool near = std::max(std::abs(at.x() - from.x), std::abs(at.y() - from.y)) < kCapWake ||
                      std::max(std::abs(at.x() - to.x), std::abs(at.y() - to.y)) < kCapWake;
    if (near) {
      cap->forceActivationState(DISABLE_DEACTIVATION);
    } else if (button_depression(i) < 1e-4 && cap->getLinearVelocity().length2() < 1e-8) {
      cap->forceActivationState(ISLAND_SLEEPING);
    }
  }
}

void GripperWorld::LatchLights() {
  const double latch = scene_.button_latch_fraction * scene_.button_travel;
  for (int i = 0; i < button_count(); ++i) {
    if (!lights_[i] && button_depression(i) >= latch) lights_[i] = true;
  }
}

CubePose GripperWorld::cube(int i) const {
  const btTransform& pose = cubes_[i]->getWorldTransform();
  CubePose out;
  out.x = pose.getOrigin().x();
  out.y = pose.getOrigin().y();
  out.z = pose.getOrigin().z();
  out.up = pose.getBasis().getColumn(2).z();
  return out;
}

double GripperWorld::button_depression(int i) const {
  return RestZ(scene_) - buttons_[i]->getWorldTransform().getOrigin().z();
}

}  // namespace stitchlab::sim
