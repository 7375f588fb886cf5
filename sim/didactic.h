#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "sim/manipulation_task.h"

namespace stitchlab::sim {

// Didactic: two areas, A (left) and B (right), each with a cube. The training set has three
// demonstrations (paper, figure 1): a pick-and-place inside A, one inside B, and a move of the
// empty gripper from above A to above B. The test composes them: start above A, end above B
// (both inpainted), and succeed when the cube that started in A rests upright inside B.
// Demonstration i is the (i mod 3)-th of them. No primitives (the paper defines none).
class Didactic final : public ManipulationTask {
 public:
  static absl::StatusOr<Didactic> Create(const ManipulationOptions& options);

  std::string name() const override { return "didactic"; }
  int primitive_universe() const override { return 0; }
  Demonstration DemonstrationAt(int index, uint64_t seed) const override;
  std::vector<int32_t> Primitives(const GripperWorld&) const override { return {}; }
  bool Succeeded(const GripperWorld& world, const std::vector<int32_t>& primitives) const override;

  // The test's inpainted start (above A, open) and goal (above B, open).
  GripperState above_a() const;
  GripperState above_b() const;
  // The keypoints of the test's composed task: pick A's cube, place it in B.
  std::vector<Keypoint> PickInAPlaceInB() const;
  // Whether cube i (0: A's, 1: B's) rests upright inside area `area` (0: A, 1: B).
  bool RestsIn(const GripperWorld& world, int cube, int area) const;

 private:
  explicit Didactic(const ManipulationOptions& options);
};

}  // namespace stitchlab::sim
