#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "sim/maze.h"

namespace stitchlab::sim {

// A walk of the goal-conditioned dataset: from intersection `start` to intersection `goal`
// (ids as in Maze: row * (N + 1) + col).
struct GoalWalk {
  int start = 0;
  int goal = 0;
  Rollout rollout;
};

// Maze-GC (docs/spec.md §1): the maze, with walks between points on its edge. The dataset, as
// released: one monotone walk from each border intersection to each of the four corners (choosing
// the horizontal or the vertical step at random while both remain), plus the corner-to-corner
// demonstrations of the plain maze mirrored in x, in y and in both (for N = 5 and 50 corner
// walks: 80 + 200 = 280 walks). Evaluation: the ordered border pairs (s, g) that no training
// trajectory connects, i.e. none passes within 0.1 of s and later within 0.1 of g; success is
// reaching g alive. Immutable; thread-safe like Maze.
class MazeGoalConditioned {
 public:
  static absl::StatusOr<MazeGoalConditioned> Create(const MazeOptions& options);

  const Maze& maze() const { return maze_; }
  // Border intersections in clockwise order from the top-left corner.
  std::vector<int> BorderIntersections() const;
  std::pair<double, double> Position(int intersection) const;

  std::vector<GoalWalk> Dataset(uint64_t seed, int corner_walks = 50) const;
  std::vector<std::pair<int, int>> EvaluationPairs(const std::vector<Trajectory>& training) const;
  // True if some state of `t` comes within 0.1 of `start` and a later one within 0.1 of `goal`.
  bool Connects(const Trajectory& t, int start, int goal) const;
  Rollout Execute(const Trajectory& plan, int goal) const;

 private:
  explicit MazeGoalConditioned(Maze maze) : maze_(std::move(maze)) {}
  GoalWalk MonotoneWalk(int start, int goal, uint64_t seed) const;

  Maze maze_;
};

}  // namespace stitchlab::sim
