#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "sim/manipulation_task.h"

namespace stitchlab::sim {

// Well-Plate: nine blocks fill a 3×3 start plate; a demonstration moves three of them, one at a
// time, into cells of an empty 3×3 goal plate. Cells are numbered row-major 0..8 on each plate.
//
// Descriptions as the paper builds them (appendix, data collection): the 81 (start cell, goal
// cell) pairs are shuffled and 76 drawn; descriptions first cover the drawn pairs, grouping them
// into triples without a repeated start or goal cell, then random such triples of drawn pairs
// fill up to `count`. (Which pairs the fill may reuse is not said; here only the 76 drawn, so
// the 5 undrawn pairs are never demonstrated.)
//
// Primitives, read from the final block poses: start cell i empty (id i) and goal cell j
// occupied (id 9 + j); a block is in a cell when it rests upright on its plate within 2 cm of
// the cell's centre. A demonstration has 6. Success: 3 start cells emptied and 3 goal cells
// filled.
class WellPlate final : public ManipulationTask {
 public:
  static constexpr int kCells = 9;
  using Move = std::pair<int, int>;  // (start cell, goal cell).
  using Description = std::array<Move, 3>;

  static absl::StatusOr<WellPlate> Create(const ManipulationOptions& options);

  std::string name() const override { return "well_plate"; }
  int primitive_universe() const override { return 2 * kCells; }
  Demonstration DemonstrationAt(int index, uint64_t seed) const override;
  std::vector<int32_t> Primitives(const GripperWorld& world) const override;
  bool Succeeded(const GripperWorld& world, const std::vector<int32_t>& primitives) const override;

  static std::vector<Description> Descriptions(int count, uint64_t seed);
  static std::vector<int32_t> DescribedPrimitives(const std::vector<Move>& moves);
  std::vector<Keypoint> MoveKeypoints(const std::vector<Move>& moves) const;
  std::pair<double, double> StartCell(int cell) const;
  std::pair<double, double> GoalCell(int cell) const;

 private:
  explicit WellPlate(const ManipulationOptions& options);
};

}  // namespace stitchlab::sim
