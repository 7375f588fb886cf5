#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "sim/episode.h"
#include "sim/gripper_world.h"
#include "sim/manipulation_scene.h"
#include "sim/trajectory.h"

namespace stitchlab::sim {

// A pose the scripted demonstrator drives the gripper to. `exact` keypoints (grasps, places,
// presses) are reached as given and held for the demonstrator's dwell; the others (hovering,
// transit) take its keypoint noise and are passed through.
struct Keypoint {
  GripperState target;
  bool exact = true;
};

// A scripted demonstration: the rollout, and the primitives its description says it yields
// (the colour order of a stack, the cells of a well-plate move, the lights pressed).
struct Demonstration {
  Rollout rollout;
  std::vector<int32_t> described;
};

struct ManipulationOptions {
  int episode_steps = 0;          // 0: the task's default.
  double keypoint_noise = 0.002;  // σ (metres) of the demonstrator's transit keypoints.
  // Control steps the demonstrator holds each exact keypoint. Skip planning samples a plan every
  // `skip` steps and interpolates between; a dwell of at least `skip` keeps a sample at every
  // grasp, place and press, so that down-sampled demonstrations still do what they did.
  int dwell_steps = 8;
};

// INVALID_ARGUMENT naming the field unless episode_steps >= 0, 0 <= keypoint_noise <= 0.01 and
// 0 <= dwell_steps <= 100.
absl::Status CheckManipulationOptions(const ManipulationOptions& options);

// What the manipulation tasks share: a Cartesian gripper (state x, y, z, opening) in a Bullet
// world built from an immutable scene, a plan-following controller and a keypoint-following
// demonstrator. A task is immutable; every rollout builds its own GripperWorld, so one task
// serves any number of rollouts on any number of threads.
//
// Rollouts have episode_steps() + 1 states (the start, then one per control step). A rollout
// survives unless its plan holds a non-finite state or a cube leaves the workspace; primitives
// and success are read from the world at the end of the episode.
class ManipulationTask {
 public:
  virtual ~ManipulationTask() = default;

  virtual std::string name() const = 0;
  // Primitive ids are in [0, primitive_universe()).
  virtual int primitive_universe() const = 0;
  // Scripted demonstration `index` of a seed's list: deterministic, and the same whatever the
  // list's length, so a list can be recorded in any order or on several threads.
  virtual Demonstration DemonstrationAt(int index, uint64_t seed) const = 0;
  // The primitives a finished world shows, sorted.
  virtual std::vector<int32_t> Primitives(const GripperWorld& world) const = 0;
  virtual bool Succeeded(const GripperWorld& world,
                         const std::vector<int32_t>& primitives) const = 0;

  // Demonstrations 0 … count − 1 of `seed`.
  std::vector<Demonstration> Demonstrate(int count, uint64_t seed) const;

  const ManipulationScene& scene() const { return scene_; }
  const ManipulationOptions& options() const { return options_; }
  int state_dim() const { return 4; }
  int episode_steps() const { return episode_steps_; }
  // The state unconditional plans start from: the gripper's home.
  std::vector<float> StartState() const;

  // Follows a state plan (indexed by control step, its last state held once it runs out) from
  // the plan's first state: each step moves toward the next plan state from the measured one,
  // capped at the gripper's per-step limits (a saturated P controller on position and gap).
  Rollout Execute(const Trajectory& plan) const;
  // The same controller piece by piece (sim/episode.h), from `start` (x, y, z, opening), for
  // planners that replan from the simulated state.
  std::unique_ptr<Episode> Begin(const GripperState& start) const;
  // The scripted demonstrator: from `start`, drives the gripper to each keypoint in turn with
  // an impedance-style law (a step of half the remaining error, capped), then holds the last one.
  Rollout FollowKeypoints(const std::vector<Keypoint>& keypoints, const GripperState& start) const;
  // FollowKeypoints from `start` (default: the scene's home) with the demonstrator's noise,
  // drawn from `seed`.
  Rollout RunDemonstrator(std::vector<Keypoint> keypoints, uint64_t seed,
                          std::optional<GripperState> start = std::nullopt) const;

 protected:
  ManipulationTask(ManipulationScene scene, const ManipulationOptions& options,
                   int default_episode_steps);

 private:
  friend class ManipulationEpisode;
  Rollout Finish(const GripperWorld& world, Trajectory executed, bool survived) const;

  ManipulationScene scene_;
  ManipulationOptions options_;
  int episode_steps_;
};

}  // namespace stitchlab::sim
