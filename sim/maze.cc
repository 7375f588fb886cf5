#include "sim/maze.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "absl/strings/str_cat.h"
#include "sim/maze_world.h"
#include "sim/seeding.h"

namespace stitchlab::sim {
namespace {

// Half-width of the box around an intersection that counts as visiting it (as released).
constexpr double kVisitBox = 0.06;
// The demonstrator moves on to the next intersection once within this distance.
constexpr double kSwitchDistance = 0.025;
// Success: within this distance of the goal at the end of the episode, alive.
constexpr double kGoalDistance = 0.05;

// Moves (x, y) by (dx, dy) capped to length `cap`.
void Step(double& x, double& y, double dx, double dy, double cap) {
  const double norm = std::hypot(dx, dy);
  if (norm > cap) {
    dx *= cap / norm;
    dy *= cap / norm;
  }
  x += dx;
  y += dy;
}

// Tracks the kill rule over an episode: dead after `limit` consecutive steps inside a block.
// Observe is called once per recorded state, so the k-th call is control step k.
class KillRule {
 public:
  explicit KillRule(int limit) : limit_(std::max(1, limit)) {}
  void Observe(bool inside) {
    inside_run_ = inside ? inside_run_ + 1 : 0;
    if (inside_run_ >= limit_ && !dead_) {
      dead_ = true;
      fatal_entry_ = observed_ - inside_run_ + 1;
    }
    ++observed_;
  }
  bool dead() const { return dead_; }
  // The step at which the fatal run inside a block began; -1 while alive.
  int fatal_entry() const { return fatal_entry_; }

 private:
  int limit_;
  int inside_run_ = 0;
  int observed_ = 0;
  int fatal_entry_ = -1;
  bool dead_ = false;
};

}  // namespace

absl::StatusOr<Maze> Maze::Create(const MazeOptions& options) {
  if (options.size < 2 || options.size > 64) {
    return absl::InvalidArgumentError(
        absl::StrCat("maze.size: must be in [2, 64], got ", options.size));
  }
  if (!(options.max_step > 0) || !(options.action_noise >= 0) || options.kill_after_steps < 0 ||
      options.episode_steps < 0) {
    return absl::InvalidArgumentError(
        "maze: max_step > 0, action_noise, kill_after_steps and "
        "episode_steps >= 0 required");
  }
  return Maze(options);
}

Maze::Maze(const MazeOptions& options)
    : options_(options),
      episode_steps_(options.episode_steps > 0 ? options.episode_steps
                                               : (options.size <= 5 ? 500 : 1000)) {
  const int n = options_.size;
  const double side = block_side();
  for (int row = 0; row < n; ++row) {
    for (int col = 0; col < n; ++col) {
      // Block k spans [−1 + 0.4/n + 2k/n, … + 1.2/n] on each axis.
      const double x = -1 + 0.4 / n + 2.0 * col / n + side / 2;
      const double y = 1 - 0.4 / n - 2.0 * row / n - side / 2;
      blocks_.emplace_back(x, y);
    }
  }
}

double Maze::Coordinate(int k) const {
  const int n = size();
  const double first = -1 + 0.2 / n;
  return first + k * (2 * (1 - 0.2 / n)) / n;
}

bool Maze::InsideBlock(double x, double y) const {
  const double half = block_side() / 2;
  for (const auto& [bx, by] : blocks_) {
    if (std::abs(x - bx) < half && std::abs(y - by) < half) return true;
  }
  return false;
}

std::vector<int32_t> Maze::Primitives(const Trajectory& executed) const {
  const int n = size();
  const double spacing = Coordinate(1) - Coordinate(0);
  std::vector<bool> seen(static_cast<size_t>(primitive_universe()), false);
  for (int t = 0; t < executed.length(); ++t) {
    const double x = executed.state(t)[0], y = executed.state(t)[1];
    const int col = static_cast<int>(std::lround((x - Coordinate(0)) / spacing));
    const int row = static_cast<int>(std::lround((-y - Coordinate(0)) / spacing));
    if (col < 0 || col > n || row < 0 || row > n) continue;
    if (std::abs(x - IntersectionX(col)) <= kVisitBox &&
        std::abs(y - IntersectionY(row)) <= kVisitBox) {
      seen[static_cast<size_t>(row * (n + 1) + col)] = true;
    }
  }
  std::vector<int32_t> ids;
  for (size_t i = 0; i < seen.size(); ++i) {
    if (seen[i]) ids.push_back(static_cast<int32_t>(i));
  }
  return ids;
}

std::vector<int32_t> Maze::PathPrimitives(const std::vector<bool>& moves) const {
  int row = 0, col = 0;
  std::vector<int32_t> ids = {0};
  for (bool right : moves) {
    right ? ++col : ++row;
    ids.push_back(row * (size() + 1) + col);
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

int64_t Maze::CountMonotonePaths() const {
  // Depth-first over (row, col), counting every right/down route from the start to the goal.
  const int n = size();
  int64_t count = 0;
  std::vector<std::pair<int, int>> stack = {{0, 0}};
  while (!stack.empty()) {
    auto [row, col] = stack.back();
    stack.pop_back();
    if (row == n && col == n) {
      ++count;
      continue;
    }
    if (col < n) stack.emplace_back(row, col + 1);
    if (row < n) stack.emplace_back(row + 1, col);
  }
  return count;
}

namespace {

// The maze's controller as an Episode: action = target − position, capped at max_step; the
// kill rule counts consecutive steps inside a block.
class MazeEpisode final : public Episode {
 public:
  MazeEpisode(const Maze& maze, std::pair<double, double> start, std::pair<double, double> goal)
      : Episode(maze.episode_steps(), 2),
        maze_(maze),
        world_(maze.blocks(), maze.block_side()),
        kill_(maze.options().strict_collision ? 1 : maze.options().kill_after_steps),
        x_(start.first),
        y_(start.second),
        goal_(goal) {
    kill_.Observe(world_.MoveAgent(x_, y_));
    RecordPosition();
  }

  std::vector<float> State() const override {
    return {static_cast<float>(x_), static_cast<float>(y_)};
  }

  Rollout Finish() override {
    Rollout rollout;
    rollout.survived = !kill_.dead() && !unusable_plan_;
    rollout.fatal_entry_step = kill_.fatal_entry();
    rollout.succeeded =
        rollout.survived && std::hypot(x_ - goal_.first, y_ - goal_.second) <= kGoalDistance;
    rollout.primitives = maze_.Primitives(executed());
    rollout.executed = TakeExecuted();
    return rollout;
  }

 private:
  void StepToward(const float* target) override {
    if (target == nullptr) unusable_plan_ = true;
    if (!kill_.dead() && !unusable_plan_) {
      Step(x_, y_, target[0] - x_, target[1] - y_, maze_.options().max_step);
      kill_.Observe(world_.MoveAgent(x_, y_));
    }
    RecordPosition();
  }
  void RecordPosition() {
    const float state[2] = {static_cast<float>(x_), static_cast<float>(y_)};
    Record(state);
  }

  const Maze& maze_;
  MazeWorld world_;
  KillRule kill_;
  double x_, y_;
  std::pair<double, double> goal_;
  bool unusable_plan_ = false;
};

}  // namespace

Rollout Maze::Execute(const Trajectory& plan) const { return Execute(plan, Goal()); }

Rollout Maze::Execute(const Trajectory& plan, std::pair<double, double> goal) const {
  if (plan.length() == 0 || plan.state_dim != 2) {
    Rollout rollout;
    rollout.executed.state_dim = 2;
    rollout.survived = false;
    return rollout;
  }
  std::unique_ptr<Episode> episode = Begin({plan.state(0)[0], plan.state(0)[1]}, goal);
  episode->Follow(plan, episode_steps_);
  return episode->Finish();
}

std::unique_ptr<Episode> Maze::Begin(std::pair<double, double> start,
                                     std::pair<double, double> goal) const {
  return std::make_unique<MazeEpisode>(*this, start, goal);
}

Rollout Maze::Walk(int row, int col, const std::vector<Move>& moves, uint64_t seed) const {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, options_.action_noise);
  double x = IntersectionX(col), y = IntersectionY(row);
  std::vector<std::pair<double, double>> waypoints;
  for (Move move : moves) {
    switch (move) {
      case Move::kRight:
        ++col;
        break;
      case Move::kLeft:
        --col;
        break;
      case Move::kDown:
        ++row;
        break;
      case Move::kUp:
        --row;
        break;
    }
    waypoints.emplace_back(IntersectionX(col), IntersectionY(row));
  }
  if (waypoints.empty()) waypoints.emplace_back(IntersectionX(col), IntersectionY(row));
  Rollout walk;
  walk.executed.state_dim = 2;
  MazeWorld world(blocks_, block_side());
  KillRule kill(options_.strict_collision ? 1 : options_.kill_after_steps);
  size_t next = 0;
  float state[2] = {static_cast<float>(x), static_cast<float>(y)};
  kill.Observe(world.MoveAgent(x, y));  // the start, state 0, as an episode observes it.
  walk.executed.Append(state);
  for (int t = 0; t < episode_steps_; ++t) {
    if (next + 1 < waypoints.size() &&
        std::hypot(waypoints[next].first - x, waypoints[next].second - y) < kSwitchDistance) {
      ++next;
    }
    if (!kill.dead()) {
      Step(x, y, waypoints[next].first - x + noise(rng), waypoints[next].second - y + noise(rng),
           options_.max_step);
      kill.Observe(world.MoveAgent(x, y));
    }
    state[0] = static_cast<float>(x);
    state[1] = static_cast<float>(y);
    walk.executed.Append(state);
  }
  walk.survived = !kill.dead();
  walk.fatal_entry_step = kill.fatal_entry();
  walk.succeeded = walk.survived && std::hypot(x - waypoints.back().first,
                                               y - waypoints.back().second) <= kGoalDistance;
  walk.primitives = Primitives(walk.executed);
  return walk;
}

std::vector<bool> Maze::DemonstrationRoute(uint64_t seed, int index) const {
  const int n = size();
  std::mt19937_64 rng(SplitMix(seed, 2 * static_cast<uint64_t>(index)));
  std::bernoulli_distribution coin(0.5);
  std::vector<bool> moves;
  for (int row = 0, col = 0; row < n || col < n;) {
    const bool right = row == n || (col < n && coin(rng));
    right ? ++col : ++row;
    moves.push_back(right);
  }
  return moves;
}

std::vector<Rollout> Maze::Demonstrate(int count, uint64_t seed) const {
  std::vector<Rollout> demos;
  for (int i = 0; i < count; ++i) {
    std::vector<Move> moves;
    for (bool right : DemonstrationRoute(seed, i))
      moves.push_back(right ? Move::kRight : Move::kDown);
    demos.push_back(Walk(0, 0, moves, SplitMix(seed, 2 * static_cast<uint64_t>(i) + 1)));
  }
  return demos;
}

}  // namespace stitchlab::sim
