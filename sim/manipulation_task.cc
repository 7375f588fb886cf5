#include "sim/manipulation_task.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "absl/strings/str_cat.h"

namespace stitchlab::sim {
namespace {

// The demonstrator's impedance law: each step covers this fraction of the remaining error.
constexpr double kGain = 0.5;
// A keypoint is reached when position and gap are this close (or the gap is stopped by a cube).
constexpr double kReached = 5e-4;
// A cube this far outside the gripper's workspace has left the scene.
constexpr double kWorkspaceSlack = 0.05;

// `from` moved toward `to` by the controller's caps: the xyz step's length at most max_step,
// the gap's change at most max_opening_step.
GripperState Toward(const GripperState& from, const GripperState& to, const GripperLimits& limits,
                    double gain) {
  double dx = gain * (to.x - from.x), dy = gain * (to.y - from.y), dz = gain * (to.z - from.z);
  const double norm = std::sqrt(dx * dx + dy * dy + dz * dz);
  if (norm > limits.max_step) {
    const double scale = limits.max_step / norm;
    dx *= scale;
    dy *= scale;
    dz *= scale;
  }
  const double dg =
      std::clamp(to.opening - from.opening, -limits.max_opening_step, limits.max_opening_step);
  return {from.x + dx, from.y + dy, from.z + dz, from.opening + dg};
}

void Append(Trajectory& t, const GripperState& s) {
  const float state[4] = {static_cast<float>(s.x), static_cast<float>(s.y), static_cast<float>(s.z),
                          static_cast<float>(s.opening)};
  t.Append(state);
}

bool Finite(const float* state) {
  return std::isfinite(state[0]) && std::isfinite(state[1]) && std::isfinite(state[2]) &&
         std::isfinite(state[3]);
}

}  // namespace

absl::Status CheckManipulationOptions(const ManipulationOptions& options) {
  if (options.episode_steps < 0 || options.episode_steps > 100000) {
    return absl::InvalidArgumentError(
        absl::StrCat("task.episode_steps: must be in [0, 100000], got ", options.episode_steps));
  }
  if (!(options.keypoint_noise >= 0 && options.keypoint_noise <= 0.01)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "task.keypoint_noise: must be in [0, 0.01] metres, got ", options.keypoint_noise));
  }
  if (options.dwell_steps < 0 || options.dwell_steps > 100) {
    return absl::InvalidArgumentError(
        absl::StrCat("task.dwell_steps: must be in [0, 100], got ", options.dwell_steps));
  }
  return absl::OkStatus();
}

ManipulationTask::ManipulationTask(ManipulationScene scene, const ManipulationOptions& options,
                                   int default_episode_steps)
    : scene_(std::move(scene)),
      options_(options),
      episode_steps_(options.episode_steps > 0 ? options.episode_steps : default_episode_steps) {}

std::vector<Demonstration> ManipulationTask::Demonstrate(int count, uint64_t seed) const {
  std::vector<Demonstration> demos;
  for (int i = 0; i < count; ++i) demos.push_back(DemonstrationAt(i, seed));
  return demos;
}

std::vector<float> ManipulationTask::StartState() const {
  const GripperState& h = scene_.home;
  return {static_cast<float>(h.x), static_cast<float>(h.y), static_cast<float>(h.z),
          static_cast<float>(h.opening)};
}

// The plan-following controller as an Episode: each step moves toward the next plan state from
// the measured one, capped at the gripper's limits; a non-finite target holds the gripper and
// marks the rollout as not survived.
class ManipulationEpisode final : public Episode {
 public:
  ManipulationEpisode(const ManipulationTask& task, const GripperState& start)
      : Episode(task.episode_steps(), 4), task_(task), world_(task.scene(), start) {
    RecordGripper();
  }

  std::vector<float> State() const override {
    const GripperState g = world_.gripper();
    return {static_cast<float>(g.x), static_cast<float>(g.y), static_cast<float>(g.z),
            static_cast<float>(g.opening)};
  }

  Rollout Finish() override { return task_.Finish(world_, TakeExecuted(), finite_); }

 private:
  void StepToward(const float* next) override {
    GripperState target = world_.gripper();
    if (next != nullptr && Finite(next)) {
      target =
          Toward(world_.gripper(), {next[0], next[1], next[2], next[3]}, task_.scene().gripper, 1);
    } else {
      finite_ = false;
    }
    world_.Step(target);
    RecordGripper();
  }
  void RecordGripper() {
    const std::vector<float> state = State();
    Record(state.data());
  }

  const ManipulationTask& task_;
  GripperWorld world_;
  bool finite_ = true;
};

Rollout ManipulationTask::Execute(const Trajectory& plan) const {
  if (plan.length() == 0 || plan.state_dim != 4 || !Finite(plan.state(0))) {
    Rollout rollout;
    rollout.executed.state_dim = 4;
    rollout.survived = false;
    return rollout;
  }
  const float* first = plan.state(0);
  std::unique_ptr<Episode> episode = Begin({first[0], first[1], first[2], first[3]});
  episode->Follow(plan, episode_steps_);
  return episode->Finish();
}

std::unique_ptr<Episode> ManipulationTask::Begin(const GripperState& start) const {
  return std::make_unique<ManipulationEpisode>(*this, start);
}

Rollout ManipulationTask::FollowKeypoints(const std::vector<Keypoint>& keypoints,
                                          const GripperState& start) const {
  Trajectory executed;
  executed.state_dim = 4;
  GripperWorld world(scene_, start);
  Append(executed, world.gripper());
  size_t next = 0;
  int held_for = 0;  // steps the current exact keypoint has been held.
  for (int t = 0; t < episode_steps_; ++t) {
    const GripperState now = world.gripper();
    if (next < keypoints.size()) {
      const GripperState& goal = keypoints[next].target;
      const double position_error =
          std::sqrt((goal.x - now.x) * (goal.x - now.x) + (goal.y - now.y) * (goal.y - now.y) +
                    (goal.z - now.z) * (goal.z - now.z));
      // A held cube stops the fingers short of a closing keypoint: that counts as reached.
      const bool gap_reached = std::abs(goal.opening - now.opening) < kReached ||
                               (world.held() >= 0 && goal.opening < now.opening);
      if (position_error < kReached && gap_reached) {
        if (!keypoints[next].exact || held_for >= options_.dwell_steps) {
          ++next;
          held_for = 0;
        } else {
          ++held_for;
        }
      }
    }
    const GripperState& goal =
        keypoints.empty() ? start : keypoints[std::min(next, keypoints.size() - 1)].target;
    world.Step(Toward(now, goal, scene_.gripper, kGain));
    Append(executed, world.gripper());
  }
  return Finish(world, std::move(executed), true);
}

Rollout ManipulationTask::RunDemonstrator(std::vector<Keypoint> keypoints, uint64_t seed,
                                          std::optional<GripperState> start) const {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0, options_.keypoint_noise);
  if (options_.keypoint_noise > 0) {
    for (Keypoint& k : keypoints) {
      if (k.exact) continue;
      k.target.x += noise(rng);
      k.target.y += noise(rng);
      k.target.z += std::abs(noise(rng));  // transit never dips toward what it clears.
    }
  }
  return FollowKeypoints(keypoints, start.value_or(scene_.home));
}

Rollout ManipulationTask::Finish(const GripperWorld& world, Trajectory executed,
                                 bool survived) const {
  const GripperLimits& limits = scene_.gripper;
  for (int i = 0; i < world.cube_count(); ++i) {
    const CubePose pose = world.cube(i);
    if (!std::isfinite(pose.x) || pose.x < limits.min_x - kWorkspaceSlack ||
        pose.x > limits.max_x + kWorkspaceSlack || pose.y < limits.min_y - kWorkspaceSlack ||
        pose.y > limits.max_y + kWorkspaceSlack || pose.z < -kWorkspaceSlack) {
      survived = false;
    }
  }
  Rollout rollout;
  rollout.executed = std::move(executed);
  rollout.survived = survived;
  rollout.primitives = Primitives(world);
  for (int i = 0; i < world.cube_count(); ++i) {
    const CubePose pose = world.cube(i);
    rollout.final_cubes.insert(rollout.final_cubes.end(),
                               {static_cast<float>(pose.x), static_cast<float>(pose.y),
                                static_cast<float>(pose.z), static_cast<float>(pose.up)});
  }
  for (int i = 0; i < world.button_count(); ++i) rollout.final_lights.push_back(world.light(i));
  rollout.succeeded = survived && Succeeded(world, rollout.primitives);
  return rollout;
}

}  // namespace stitchlab::sim
