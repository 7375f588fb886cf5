#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "sim/episode.h"
#include "sim/trajectory.h"

namespace stitchlab::sim {

struct MazeOptions {
  int size = 5;                   // N: an N×N grid of square blocks.
  int episode_steps = 0;          // 0: 500 for N ≤ 5, 1000 above.
  bool strict_collision = false;  // any contact with a block kills, instead of kill_after_steps.
  int kill_after_steps = 10;      // consecutive steps inside a block that kill the agent.
  double action_noise = 0.025;    // demonstrator's Gaussian action noise σ per axis.
  double max_step = 0.01;         // the agent moves at most this far per step.
};

// The maze of the study, with geometry as released (docs/spec.md §1): world [-1, 1]², N×N blocks of
// side 1.2/N, interior corridors 0.8/N wide, border corridors 0.4/N; N+1 intersection coordinates
// per axis evenly spaced from −1 + 0.2/N to 1 − 0.2/N; start top-left, goal bottom-right.
// A Maze is an immutable description: Execute() and Demonstrate() build their own Bullet world
// per call, so one Maze serves any number of rollouts on any number of threads.
//
// State: (x, y). Primitives: intersection ids `row * (N + 1) + col` (row 0 at the top, col 0 at
// the left) of the intersections some executed state came within ±0.06 of on both axes.
class Maze {
 public:
  static absl::StatusOr<Maze> Create(const MazeOptions& options);

  const MazeOptions& options() const { return options_; }
  int size() const { return options_.size; }
  int episode_steps() const { return episode_steps_; }
  int state_dim() const { return 2; }
  int primitive_universe() const { return (size() + 1) * (size() + 1); }
  // Intersection coordinate k of n + 1 along an axis (x grows to the right, y upwards; row 0 is
  // the top row, at the largest y).
  double Coordinate(int k) const;
  double IntersectionX(int col) const { return Coordinate(col); }
  double IntersectionY(int row) const { return -Coordinate(row); }
  // Blocks as (centre x, centre y); side block_side().
  const std::vector<std::pair<double, double>>& blocks() const { return blocks_; }
  double block_side() const { return 1.2 / size(); }
  bool InsideBlock(double x, double y) const;

  // Runs the plan-following controller (action = next plan state − current state, capped at
  // max_step) in a Bullet world for episode_steps() steps, starting at the plan's first state;
  // the plan is indexed by time step and its last state is held once it runs out. Success:
  // alive and within 0.05 of `goal` (default: the bottom-right corner) at the end.
  Rollout Execute(const Trajectory& plan) const;
  Rollout Execute(const Trajectory& plan, std::pair<double, double> goal) const;
  // The same controller piece by piece (sim/episode.h), from `start` (x, y), for planners that
  // replan from the simulated state; success as for Execute.
  std::unique_ptr<Episode> Begin(std::pair<double, double> start,
                                 std::pair<double, double> goal) const;
  std::pair<double, double> Goal() const { return {IntersectionX(size()), IntersectionY(size())}; }
  // The scripted demonstrator walking from intersection (row, col) through `moves` (each one
  // intersection right, left, down or up), with Gaussian action noise, then hovering at the
  // last intersection until the episode ends. Deterministic for a seed.
  enum class Move { kRight, kLeft, kDown, kUp };
  Rollout Walk(int row, int col, const std::vector<Move>& moves, uint64_t seed) const;
  // `count` scripted demonstrations (right or down at random at each intersection, Gaussian
  // action noise), each executed from the start; deterministic for a seed.
  std::vector<Rollout> Demonstrate(int count, uint64_t seed) const;
  // The route of demonstration `index` for `seed`: its moves (true = right, false = down), right
  // or down with p = 0.5 at each intersection, only right along the bottom edge, only down
  // along the right edge.
  std::vector<bool> DemonstrationRoute(uint64_t seed, int index) const;
  // The primitives of an executed trajectory.
  std::vector<int32_t> Primitives(const Trajectory& executed) const;
  // The intersection ids of a monotone path given as its moves (true = right, false = down).
  std::vector<int32_t> PathPrimitives(const std::vector<bool>& moves) const;
  // Number of monotone (right/down) paths from start to goal, counted by enumeration.
  int64_t CountMonotonePaths() const;

 private:
  explicit Maze(const MazeOptions& options);

  MazeOptions options_;
  int episode_steps_;
  std::vector<std::pair<double, double>> blocks_;
};

}  // namespace stitchlab::sim
