#include "worker/task_runtime.h"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <thread>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "proto/names.h"
#include "sim/block_stack.h"
#include "sim/didactic.h"
#include "sim/lights.h"
#include "sim/maze_render.h"
#include "sim/scene_render.h"
#include "sim/well_plate.h"

namespace stitchlab::worker {
namespace {

template <typename Task, typename... Args>
absl::StatusOr<std::unique_ptr<sim::ManipulationTask>> Make(Args&&... args) {
  STITCHLAB_ASSIGN_OR_RETURN(Task task, Task::Create(std::forward<Args>(args)...));
  return std::unique_ptr<sim::ManipulationTask>(std::make_unique<Task>(std::move(task)));
}

std::string KindName(v1::TaskKind kind) {
  return ShortEnumName(v1::TaskKind_descriptor()->FindValueByNumber(kind));
}

}  // namespace

sim::MazeOptions MazeOptionsFrom(const v1::MazeConfig& config) {
  sim::MazeOptions options;
  if (config.size() > 0) options.size = config.size();
  options.episode_steps = config.episode_steps();
  options.strict_collision = config.strict_collision();
  if (config.kill_after_steps() > 0) options.kill_after_steps = config.kill_after_steps();
  if (config.action_noise() > 0) options.action_noise = config.action_noise();
  if (config.max_step() > 0) options.max_step = config.max_step();
  return options;
}

absl::StatusOr<std::unique_ptr<sim::ManipulationTask>> MakeManipulationTask(
    const v1::TaskConfig& config) {
  sim::ManipulationOptions options;
  options.episode_steps = config.episode_steps();
  if (config.keypoint_noise() != 0) options.keypoint_noise = config.keypoint_noise();
  if (config.dwell_steps() != 0) options.dwell_steps = config.dwell_steps();
  switch (config.kind()) {
    case v1::TASK_KIND_BLOCK_STACK:
      return Make<sim::BlockStack>(options);
    case v1::TASK_KIND_WELL_PLATE:
      return Make<sim::WellPlate>(options);
    case v1::TASK_KIND_LIGHTS:
      return Make<sim::Lights>(options, config.presses() > 0 ? config.presses() : 6);
    case v1::TASK_KIND_DIDACTIC:
      return Make<sim::Didactic>(options);
    default:
      return absl::UnimplementedError(
          absl::StrCat("task.kind ", KindName(config.kind()), " is not a manipulation task"));
  }
}

sim::Trajectory TrajectoryOf(const v1::TrajectoryRecord& record, int state_dim) {
  sim::Trajectory t;
  t.state_dim = state_dim;
  t.states.assign(record.states().begin(), record.states().end());
  return t;
}

absl::StatusOr<std::unique_ptr<TaskRuntime>> TaskRuntime::Create(const v1::TaskConfig& config) {
  std::unique_ptr<TaskRuntime> runtime(new TaskRuntime());
  runtime->kind_ = config.kind();
  runtime->goal_conditioned_ = IsGoalConditioned(config.kind());
  switch (config.kind()) {
    case v1::TASK_KIND_MAZE:
    case v1::TASK_KIND_MAZE_GC: {
      STITCHLAB_ASSIGN_OR_RETURN(sim::MazeGoalConditioned gc,
                                 sim::MazeGoalConditioned::Create(MazeOptionsFrom(config.maze())));
      runtime->gc_.emplace(std::move(gc));
      break;
    }
    case v1::TASK_KIND_UNSPECIFIED:
      return absl::InvalidArgumentError(
          "task.kind: required (maze, maze_gc, block_stack, well_plate, lights, didactic)");
    default: {
      STITCHLAB_ASSIGN_OR_RETURN(runtime->manipulation_, MakeManipulationTask(config));
      if (config.kind() == v1::TASK_KIND_DIDACTIC) runtime->pairs_ = {{0, 1}};
    }
  }
  return runtime;
}

absl::StatusOr<std::unique_ptr<TaskRuntime>> TaskRuntime::Create(const v1::Dataset& dataset) {
  STITCHLAB_ASSIGN_OR_RETURN(std::unique_ptr<TaskRuntime> runtime, Create(dataset.task()));
  if (dataset.state_dim() != runtime->state_dim()) {
    return absl::InvalidArgumentError(absl::StrCat("dataset.state_dim: ", KindName(runtime->kind_),
                                                   " has ", runtime->state_dim(), ", got ",
                                                   dataset.state_dim()));
  }
  if (runtime->kind_ == v1::TASK_KIND_MAZE_GC) {
    std::vector<sim::Trajectory> training;
    for (const v1::TrajectoryRecord& record : dataset.trajectories()) {
      training.push_back(TrajectoryOf(record, dataset.state_dim()));
    }
    runtime->pairs_ = runtime->gc_->EvaluationPairs(training);
  }
  return runtime;
}

int TaskRuntime::state_dim() const {
  return manipulation_ ? manipulation_->state_dim() : gc_->maze().state_dim();
}

int TaskRuntime::primitive_universe() const {
  return manipulation_ ? manipulation_->primitive_universe() : gc_->maze().primitive_universe();
}

std::vector<float> TaskRuntime::EndpointState(int endpoint) const {
  if (manipulation_) {
    const auto* didactic = dynamic_cast<const sim::Didactic*>(manipulation_.get());
    if (didactic && endpoint == 1) {
      const sim::GripperState b = didactic->above_b();
      return {static_cast<float>(b.x), static_cast<float>(b.y), static_cast<float>(b.z),
              static_cast<float>(b.opening)};
    }
    return manipulation_->StartState();
  }
  const auto [x, y] = gc_->Position(endpoint);
  return {static_cast<float>(x), static_cast<float>(y)};
}

std::vector<float> TaskRuntime::GoalState(int goal) const {
  if (goal >= 0) return EndpointState(goal);
  if (manipulation_) return {};
  const auto [x, y] = gc_->maze().Goal();
  return {static_cast<float>(x), static_cast<float>(y)};
}

sim::Rollout TaskRuntime::Execute(const sim::Trajectory& plan, int goal) const {
  if (manipulation_) return manipulation_->Execute(plan);
  if (goal >= 0) return gc_->Execute(plan, goal);
  return gc_->maze().Execute(plan);
}

std::unique_ptr<sim::Episode> TaskRuntime::Begin(const std::vector<float>& start, int goal) const {
  if (manipulation_) return manipulation_->Begin({start[0], start[1], start[2], start[3]});
  const sim::Maze& maze = gc_->maze();
  return maze.Begin({start[0], start[1]}, goal >= 0 ? gc_->Position(goal) : maze.Goal());
}

TaskRuntime::Demonstrations TaskRuntime::Demonstrate(
    int count, uint64_t seed, int threads, const std::function<bool(int)>& progress) const {
  Demonstrations out;
  if (manipulation_) {
    out.rollouts.resize(count);
    std::atomic<int> next{0};
    std::atomic<bool> stop{false};
    std::mutex progress_mu;
    int done = 0;
    std::vector<std::thread> pool;
    for (int w = 0; w < std::max(1, threads); ++w) {
      pool.emplace_back([&] {
        for (int i = next++; i < count && !stop; i = next++) {
          out.rollouts[i] = manipulation_->DemonstrationAt(i, seed).rollout;
          std::lock_guard<std::mutex> lock(progress_mu);
          if (progress && !progress(++done)) stop = true;
        }
      });
    }
    for (std::thread& t : pool) t.join();
    out.stopped = stop;
    for (int i = 0; i < count; ++i) {
      if (kind_ == v1::TASK_KIND_DIDACTIC) {
        // Inside A, inside B, from A to B (sim::Didactic::Demonstrate).
        out.endpoints.push_back(i % 3 == 0   ? std::pair{0, 0}
                                : i % 3 == 1 ? std::pair{1, 1}
                                             : std::pair{0, 1});
      } else {
        out.endpoints.emplace_back(0, -1);
      }
    }
    return out;
  }
  if (kind_ == v1::TASK_KIND_MAZE) {
    out.rollouts = gc_->maze().Demonstrate(count, seed);
    out.endpoints.assign(count, {0, primitive_universe() - 1});
  } else {
    std::vector<sim::Trajectory> walks;
    for (sim::GoalWalk& walk : gc_->Dataset(seed, count)) {
      walks.push_back(walk.rollout.executed);
      out.rollouts.push_back(std::move(walk.rollout));
      out.endpoints.emplace_back(walk.start, walk.goal);
    }
    out.evaluation_pairs = static_cast<int>(gc_->EvaluationPairs(walks).size());
  }
  if (progress) progress(static_cast<int>(out.rollouts.size()));
  return out;
}

absl::StatusOr<std::string> TaskRuntime::RenderPng(const RolloutFigure& figure) const {
  std::string png;
  const render::PngTarget target = render::PngTarget::Bytes(&png);
  absl::Status drawn;
  if (manipulation_) {
    sim::SceneFigure scene;
    static_cast<RolloutFigure&>(scene) = figure;
    drawn = sim::RenderScenePng(*manipulation_, scene, target);
  } else {
    sim::MazeFigure maze;
    static_cast<RolloutFigure&>(maze) = figure;
    drawn = sim::RenderMazePng(gc_->maze(), maze, target);
  }
  if (!drawn.ok()) return drawn;
  return png;
}

}  // namespace stitchlab::worker
