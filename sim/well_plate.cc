#include "sim/well_plate.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <random>

#include "common/status_macros.h"
#include "sim/seeding.h"

namespace stitchlab::sim {
namespace {

constexpr double kSide = 0.035;
constexpr double kPitch = 0.06;
constexpr double kPlateHeight = 0.01;
constexpr double kPlateX = 0.15;  // start plate at −x, goal plate at +x.
constexpr double kRestZ = kPlateHeight + kSide / 2;
constexpr double kHighZ = kPlateHeight + 1.5 * kSide + 0.02;  // a carried block clears the rest.
constexpr double kDrop = 0.003;
constexpr double kInCell = 0.02;

std::pair<double, double> Cell(double plate_x, int cell) {
  return {plate_x + (cell % 3 - 1) * kPitch, (1 - cell / 3) * kPitch};
}

ManipulationScene Scene() {
  ManipulationScene scene;
  scene.gripper.max_opening = 0.05;  // open fingers pass between neighbouring blocks.
  scene.home = {0, 0, 0.1, 0.05};
  const double half = 1.5 * kPitch + 0.01;
  scene.slabs.push_back({-kPlateX, 0, half, half, kPlateHeight});
  scene.slabs.push_back({kPlateX, 0, half, half, kPlateHeight});
  for (int cell = 0; cell < WellPlate::kCells; ++cell) {
    const auto [x, y] = Cell(-kPlateX, cell);
    scene.cubes.push_back({x, y, kRestZ, kSide, cell});
  }
  return scene;
}

bool Collides(const std::vector<WellPlate::Move>& triple, const WellPlate::Move& move) {
  return std::any_of(triple.begin(), triple.end(), [&](const WellPlate::Move& m) {
    return m.first == move.first || m.second == move.second;
  });
}

}  // namespace

absl::StatusOr<WellPlate> WellPlate::Create(const ManipulationOptions& options) {
  STITCHLAB_RETURN_IF_ERROR(CheckManipulationOptions(options));
  return WellPlate(options);
}

WellPlate::WellPlate(const ManipulationOptions& options)
    : ManipulationTask(Scene(), options, 600) {}

std::pair<double, double> WellPlate::StartCell(int cell) const { return Cell(-kPlateX, cell); }
std::pair<double, double> WellPlate::GoalCell(int cell) const { return Cell(kPlateX, cell); }

std::vector<WellPlate::Description> WellPlate::Descriptions(int count, uint64_t seed) {
  std::mt19937_64 rng(SplitMix(seed, 0));
  std::vector<Move> pairs;
  for (int s = 0; s < kCells; ++s) {
    for (int g = 0; g < kCells; ++g) pairs.emplace_back(s, g);
  }
  std::shuffle(pairs.begin(), pairs.end(), rng);
  pairs.resize(76);
  std::uniform_int_distribution<size_t> pick(0, pairs.size() - 1);
  auto fill = [&](std::vector<Move>& triple) {
    while (triple.size() < 3) {
      const Move& move = pairs[pick(rng)];
      if (!Collides(triple, move)) triple.push_back(move);
    }
  };
  std::deque<Move> uncovered(pairs.begin(), pairs.end());
  std::vector<Description> out;
  while (static_cast<int>(out.size()) < count) {
    std::vector<Move> triple;
    if (!uncovered.empty()) {
      triple.push_back(uncovered.front());
      uncovered.pop_front();
      for (auto it = uncovered.begin(); it != uncovered.end() && triple.size() < 3;) {
        if (Collides(triple, *it)) {
          ++it;
        } else {
          triple.push_back(*it);
          it = uncovered.erase(it);
        }
      }
    }
    fill(triple);
    out.push_back({triple[0], triple[1], triple[2]});
  }
  return out;
}

std::vector<int32_t> WellPlate::DescribedPrimitives(const std::vector<Move>& moves) {
  std::vector<int32_t> ids;
  for (const auto& [start, goal] : moves) {
    ids.push_back(start);
    ids.push_back(kCells + goal);
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

std::vector<Keypoint> WellPlate::MoveKeypoints(const std::vector<Move>& moves) const {
  const double open = scene().gripper.max_opening;
  std::vector<Keypoint> k;
  for (const auto& [start, goal] : moves) {
    const auto [sx, sy] = StartCell(start);
    const auto [gx, gy] = GoalCell(goal);
    k.push_back({{sx, sy, kHighZ, open}, false});
    k.push_back({{sx, sy, kRestZ, open}});
    k.push_back({{sx, sy, kRestZ, 0}});
    k.push_back({{sx, sy, kHighZ, 0}, false});
    k.push_back({{gx, gy, kHighZ, 0}, false});
    k.push_back({{gx, gy, kRestZ + kDrop, 0}});
    k.push_back({{gx, gy, kRestZ + kDrop, open}});
    k.push_back({{gx, gy, kHighZ, open}, false});
  }
  return k;
}

Demonstration WellPlate::DemonstrationAt(int index, uint64_t seed) const {
  const Description drawn = Descriptions(index + 1, seed)[index];
  const std::vector<Move> moves(drawn.begin(), drawn.end());
  return {RunDemonstrator(MoveKeypoints(moves), SplitMix(seed, index + 1)),
          DescribedPrimitives(moves)};
}

std::vector<int32_t> WellPlate::Primitives(const GripperWorld& world) const {
  auto occupied = [&](std::pair<double, double> centre) {
    for (int i = 0; i < world.cube_count(); ++i) {
      const CubePose pose = world.cube(i);
      if (pose.up > 0.9 && std::hypot(pose.x - centre.first, pose.y - centre.second) <= kInCell &&
          std::abs(pose.z - kRestZ) <= kSide / 4) {
        return true;
      }
    }
    return false;
  };
  std::vector<int32_t> ids;
  for (int cell = 0; cell < kCells; ++cell) {
    if (!occupied(StartCell(cell))) ids.push_back(cell);
  }
  for (int cell = 0; cell < kCells; ++cell) {
    if (occupied(GoalCell(cell))) ids.push_back(kCells + cell);
  }
  return ids;
}

bool WellPlate::Succeeded(const GripperWorld&, const std::vector<int32_t>& primitives) const {
  const auto emptied =
      std::count_if(primitives.begin(), primitives.end(), [](int32_t id) { return id < kCells; });
  return emptied == 3 && primitives.size() == 6;
}

}  // namespace stitchlab::sim
