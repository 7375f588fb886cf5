#pragma once

#include <memory>
#include <vector>

#include "sim/manipulation_scene.h"

class btBroadphaseInterface;
class btCollisionConfiguration;
class btCollisionDispatcher;
class btCollisionShape;
class btConstraintSolver;
class btDiscreteDynamicsWorld;
class btMotionState;
class btRigidBody;
class btTypedConstraint;

namespace stitchlab::sim {

// A cube's pose at some instant.
struct CubePose {
  double x = 0, y = 0, z = 0;
  double up = 1;  // z component of the cube's local z axis: 1 upright, about 0 on its side.
};

// The mutable Bullet side of one manipulation episode: a table (a static plane at z = 0), the
// scene's slabs, its cubes as dynamic rigid bodies under gravity, its buttons as spring-loaded
// caps, and a Cartesian gripper of two kinematic fingers along x.
//
// The gripper is driven kinematically (it goes where it is told, within its workspace); what it
// touches responds physically. Closing the fingers around a cube (the cube between them, the gap
// reaching the cube's side) forms a fixed grasp constraint, and the fingers stop at the cube;
// opening them past the cube releases it, and it falls or rests where physics puts it.
// One GripperWorld per episode and thread; not thread-safe. Bullet types stay in the .cc.
class GripperWorld {
 public:
  static constexpr double kControlPeriod = 0.02;  // seconds per control step (50 Hz).
  static constexpr int kSubsteps = 8;             // physics steps per control step.

  GripperWorld(const ManipulationScene& scene, const GripperState& start);
  ~GripperWorld();
  GripperWorld(const GripperWorld&) = delete;
  GripperWorld& operator=(const GripperWorld&) = delete;

  // One control step: moves the gripper toward `target` (clamped to the workspace; the gap stops
  // at a held cube) over kControlPeriod, running the physics, then forms or releases a grasp.
  void Step(const GripperState& target);

  // The measured gripper state.
  GripperState gripper() const { return gripper_; }
  int cube_count() const { return static_cast<int>(cubes_.size()); }
  CubePose cube(int i) const;
  // The cube held by the gripper, or -1.
  int held() const { return held_; }
  int button_count() const { return static_cast<int>(buttons_.size()); }
  // Whether button i's light is on (it latches once pressed).
  bool light(int i) const { return lights_[i]; }
  // How far button i's cap is pressed down now, in metres.
  double button_depression(int i) const;

 private:
  void PlaceFingers(const GripperState& state);
  void Grasp();
  void Release();
  // Ends the released cube's exemption from finger contacts once the fingers are clear of it.
  void SeparateFromReleased();
  void ParkIdleCaps(const GripperState& from, const GripperState& to);
  void LatchLights();

  const ManipulationScene& scene_;
  GripperState gripper_;
  int held_ = -1;
  int released_ = -1;  // released, the fingers not yet clear of it.
  std::vector<bool> lights_;

  std::unique_ptr<btCollisionConfiguration> configuration_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btConstraintSolver> solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> world_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btMotionState>> motion_states_;
  std::vector<std::unique_ptr<btRigidBody>> bodies_;  // every body, owned; removed in ~.
  std::vector<std::unique_ptr<btTypedConstraint>> springs_;
  std::unique_ptr<btTypedConstraint> grasp_;
  std::vector<btRigidBody*> cubes_;
  std::vector<btRigidBody*> buttons_;
  btRigidBody* left_finger_ = nullptr;
  btRigidBody* right_finger_ = nullptr;
  btRigidBody* hand_ = nullptr;  // collides with nothing; the grasp constraint's anchor.
};

}  // namespace stitchlab::sim
