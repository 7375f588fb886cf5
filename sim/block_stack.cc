#include "sim/block_stack.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "common/status_macros.h"
#include "sim/seeding.h"

namespace stitchlab::sim {
namespace {

constexpr double kSide = 0.04;
// Transit clears what it passes over by this much.
constexpr double kClearance = 0.025;
// Cubes are released this far above where they rest, and drop.
constexpr double kDrop = 0.003;

ManipulationScene Scene() {
  ManipulationScene scene;
  scene.gripper.max_opening = 0.08;
  scene.home = {0, 0, 0.1, 0.08};
  for (int i = 0; i < BlockStack::kCubes; ++i) {
    scene.cubes.push_back({-0.25 + 0.1 * i, -0.12, kSide / 2, kSide, i});
  }
  return scene;
}

}  // namespace

absl::StatusOr<BlockStack> BlockStack::Create(const ManipulationOptions& options) {
  STITCHLAB_RETURN_IF_ERROR(CheckManipulationOptions(options));
  return BlockStack(options);
}

BlockStack::BlockStack(const ManipulationOptions& options)
    : ManipulationTask(Scene(), options, 1200) {}

std::vector<BlockStack::Order> BlockStack::Orders(int count, uint64_t seed) {
  std::vector<Order> all;
  Order order;
  std::iota(order.begin(), order.end(), 0);
  do {
    all.push_back(order);
  } while (std::next_permutation(order.begin(), order.end()));
  std::mt19937_64 rng(SplitMix(seed, 0));
  std::shuffle(all.begin(), all.end(), rng);
  std::vector<Order> chosen;
  for (int i = 0; i < count; ++i) chosen.push_back(all[i % all.size()]);
  return chosen;
}

std::vector<int32_t> BlockStack::StackPrimitives(const std::vector<int>& order) {
  std::vector<int32_t> ids;
  for (size_t level = 0; level < order.size(); ++level) {
    ids.push_back(order[level] * kCubes + static_cast<int32_t>(level));
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::vector<Keypoint> BlockStack::StackKeypoints(
    const std::vector<int>& order, const std::vector<std::pair<double, double>>& offsets) const {
  const double open = scene().gripper.max_opening;
  const auto [sx, sy] = stack_spot();
  std::vector<Keypoint> k;
  for (size_t level = 0; level < order.size(); ++level) {
    const CubeSpec& cube = scene().cubes[order[level]];
    // Carried cubes clear the stack below their level and the cubes still on the table.
    const double high = std::max<double>(level + 1, 1) * kSide + kSide / 2 + kClearance;
    const double place = (level + 0.5) * kSide + kDrop;
    const auto [ox, oy] = level < offsets.size() ? offsets[level] : std::pair{0.0, 0.0};
    k.push_back({{cube.x, cube.y, high, open}, false});
    k.push_back({{cube.x, cube.y, cube.z, open}});
    k.push_back({{cube.x, cube.y, cube.z, 0}});
    k.push_back({{cube.x, cube.y, high, 0}, false});
    k.push_back({{sx + ox, sy + oy, high, 0}, false});
    k.push_back({{sx + ox, sy + oy, place, 0}});
    k.push_back({{sx + ox, sy + oy, place, open}});
    k.push_back({{sx + ox, sy + oy, high + kSide, open}, false});
  }
  return k;
}

Demonstration BlockStack::DemonstrationAt(int index, uint64_t seed) const {
  const Order drawn = Orders(index + 1, seed)[index];
  const std::vector<int> order(drawn.begin(), drawn.end());
  return {RunDemonstrator(StackKeypoints(order), SplitMix(seed, index + 1)),
          StackPrimitives(order)};
}

std::vector<int32_t> BlockStack::Primitives(const GripperWorld& world) const {
  const auto [sx, sy] = stack_spot();
  std::vector<int32_t> ids;
  for (int i = 0; i < world.cube_count(); ++i) {
    const CubePose pose = world.cube(i);
    if (pose.up < 0.9 || std::abs(pose.x - sx) > kSide / 2 || std::abs(pose.y - sy) > kSide / 2) {
      continue;
    }
    const int level = static_cast<int>(std::lround(pose.z / kSide - 0.5));
    if (level < 0 || level >= kCubes || std::abs(pose.z - (level + 0.5) * kSide) > kSide / 4) {
      continue;
    }
    ids.push_back(scene().cubes[i].colour * kCubes + level);
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

bool BlockStack::Succeeded(const GripperWorld&, const std::vector<int32_t>& primitives) const {
  std::vector<bool> filled(kCubes, false);
  for (int32_t id : primitives) filled[id % kCubes] = true;
  return std::all_of(filled.begin(), filled.end(), [](bool f) { return f; });
}

}  // namespace stitchlab::sim
