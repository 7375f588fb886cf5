#pragma once

#include <array>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "sim/manipulation_task.h"

namespace stitchlab::sim {

// Block-Stack: six coloured cubes start in a row on the table; a demonstration stacks them at
// one spot in a given colour order, lifting each over the growing stack and placing it one cube
// higher than the last (paper, appendix: data collection). Demonstrations cover `count` of the
// 720 orders, drawn without repetition for a seed (cycling through them again past 720).
//
// Primitives (colour, level) as id colour * 6 + level, read from the final cube poses: a cube
// is at level k when it is upright, centred on the stack spot within half a side, and its
// centre is at height (k + ½) sides within a quarter side. A cube that fell is at no level.
// Success: all six levels filled.
class BlockStack final : public ManipulationTask {
 public:
  static constexpr int kCubes = 6;
  using Order = std::array<int, kCubes>;

  static absl::StatusOr<BlockStack> Create(const ManipulationOptions& options);

  std::string name() const override { return "block_stack"; }
  int primitive_universe() const override { return kCubes * kCubes; }
  Demonstration DemonstrationAt(int index, uint64_t seed) const override;
  std::vector<int32_t> Primitives(const GripperWorld& world) const override;
  bool Succeeded(const GripperWorld& world, const std::vector<int32_t>& primitives) const override;

  // The first `count` colour orders of the seed's shuffle of all 720.
  static std::vector<Order> Orders(int count, uint64_t seed);
  // The primitives of a complete stack in `order` (bottom first).
  static std::vector<int32_t> StackPrimitives(const std::vector<int>& order);
  // The demonstrator's keypoints for stacking `order` (bottom first; any prefix of an order is
  // allowed). `offsets[k]`, when given, shifts where the k-th cube is released (x, y).
  std::vector<Keypoint> StackKeypoints(
      const std::vector<int>& order,
      const std::vector<std::pair<double, double>>& offsets = {}) const;
  double cube_side() const { return scene().cubes[0].side; }
  std::pair<double, double> stack_spot() const { return {0.0, 0.12}; }

 private:
  explicit BlockStack(const ManipulationOptions& options);
};

}  // namespace stitchlab::sim
