#include "sim/maze_gc.h"

#include <cmath>
#include <random>

namespace stitchlab::sim {
namespace {

constexpr double kConnectDistance = 0.1;

uint64_t Mix(uint64_t seed, uint64_t index) {
  uint64_t z = seed ^ (0x9e3779b97f4a7c15ULL * (index + 0x51));
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Reflects a trajectory: x → −x and/or y → −y. The maze is symmetric under both.
Trajectory Mirror(const Trajectory& t, bool in_x, bool in_y) {
  Trajectory mirrored = t;
  for (int i = 0; i < mirrored.length(); ++i) {
    float* s = mirrored.states.data() + 2 * static_cast<size_t>(i);
    if (in_x) s[0] = -s[0];
    if (in_y) s[1] = -s[1];
  }
  return mirrored;
}

}  // namespace

absl::StatusOr<MazeGoalConditioned> MazeGoalConditioned::Create(const MazeOptions& options) {
  absl::StatusOr<Maze> maze = Maze::Create(options);
  if (!maze.ok()) return maze.status();
  return MazeGoalConditioned(*std::move(maze));
}

std::vector<int> MazeGoalConditioned::BorderIntersections() const {
  const int n = maze_.size();
  std::vector<int> ids;
  for (int c = 0; c < n; ++c) ids.push_back(c);                // top, left to right
  for (int r = 0; r < n; ++r) ids.push_back(r * (n + 1) + n);  // right, downwards
  for (int c = n; c > 0; --c) ids.push_back(n * (n + 1) + c);  // bottom, right to left
  for (int r = n; r > 0; --r) ids.push_back(r * (n + 1));      // left, upwards
  return ids;
}

std::pair<double, double> MazeGoalConditioned::Position(int intersection) const {
  const int n = maze_.size();
  return {maze_.IntersectionX(intersection % (n + 1)), maze_.IntersectionY(intersection / (n + 1))};
}

GoalWalk MazeGoalConditioned::MonotoneWalk(int start, int goal, uint64_t seed) const {
  const int n = maze_.size();
  int row = start / (n + 1), col = start % (n + 1);
  const int goal_row = goal / (n + 1), goal_col = goal % (n + 1);
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution coin(0.5);
  std::vector<Maze::Move> moves;
  for (int r = row, c = col; r != goal_row || c != goal_col;) {
    const bool horizontal = r == goal_row || (c != goal_col && coin(rng));
    if (horizontal) {
      moves.push_back(goal_col > c ? Maze::Move::kRight : Maze::Move::kLeft);
      c += goal_col > c ? 1 : -1;
    } else {
      moves.push_back(goal_row > r ? Maze::Move::kDown : Maze::Move::kUp);
      r += goal_row > r ? 1 : -1;
    }
  }
  return GoalWalk{start, goal, maze_.Walk(row, col, moves, Mix(seed, 1))};
}

std::vector<GoalWalk> MazeGoalConditioned::Dataset(uint64_t seed, int corner_walks) const {
  const int n = maze_.size();
  const int corners[4] = {0, n, n * (n + 1) + n, n * (n + 1)};
  std::vector<GoalWalk> walks;
  uint64_t index = 0;
  for (int start : BorderIntersections()) {
    for (int goal : corners) walks.push_back(MonotoneWalk(start, goal, Mix(seed, index++)));
  }
  const std::vector<Rollout> demos = maze_.Demonstrate(corner_walks, Mix(seed, 1u << 20));
  for (bool in_x : {false, true}) {
    for (bool in_y : {false, true}) {
      const int start = (in_y ? n * (n + 1) : 0) + (in_x ? n : 0);
      const int goal = (in_y ? 0 : n * (n + 1)) + (in_x ? 0 : n);
      for (const Rollout& demo : demos) {
        GoalWalk walk{start, goal, demo};
        walk.rollout.executed = Mirror(demo.executed, in_x, in_y);
        walk.rollout.primitives = maze_.Primitives(walk.rollout.executed);
        walks.push_back(std::move(walk));
      }
    }
  }
  return walks;
}

bool MazeGoalConditioned::Connects(const Trajectory& t, int start, int goal) const {
  const auto [sx, sy] = Position(start);
  const auto [gx, gy] = Position(goal);
  bool passed_start = false;
  for (int i = 0; i < t.length(); ++i) {
    const float* s = t.state(i);
    if (passed_start && std::hypot(s[0] - gx, s[1] - gy) < kConnectDistance) return true;
    if (std::hypot(s[0] - sx, s[1] - sy) < kConnectDistance) passed_start = true;
  }
  return false;
}

std::vector<std::pair<int, int>> MazeGoalConditioned::EvaluationPairs(
    const std::vector<Trajectory>& training) const {
  std::vector<std::pair<int, int>> pairs;
  const std::vector<int> border = BorderIntersections();
  for (int start : border) {
    for (int goal : border) {
      if (start == goal) continue;
      bool connected = false;
      for (const Trajectory& t : training) {
        if ((connected = Connects(t, start, goal))) break;
      }
      if (!connected) pairs.emplace_back(start, goal);
    }
  }
  return pairs;
}

Rollout MazeGoalConditioned::Execute(const Trajectory& plan, int goal) const {
  return maze_.Execute(plan, Position(goal));
}

}  // namespace stitchlab::sim
