#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "sim/manipulation_task.h"

namespace stitchlab::sim {

// Lights: a 4×4 panel of spring-loaded push buttons, all lights off at the start. Pressing a
// button turns its own light on (and only its own; it stays on), as in the paper's adaptation
// of OGBench's puzzle. A demonstration presses `presses` distinct random buttons in random order
// with the fingers closed. Buttons are numbered row-major from the panel's far-left corner.
//
// Primitives: the lights that are on, read from the simulated buttons (a light latches once its
// cap is pressed past 60 % of its travel). Success: at least `presses` lights on.
class Lights final : public ManipulationTask {
 public:
  static constexpr int kButtons = 16;

  static absl::StatusOr<Lights> Create(const ManipulationOptions& options, int presses = 6);

  std::string name() const override { return "lights"; }
  int primitive_universe() const override { return kButtons; }
  Demonstration DemonstrationAt(int index, uint64_t seed) const override;
  std::vector<int32_t> Primitives(const GripperWorld& world) const override;
  bool Succeeded(const GripperWorld& world, const std::vector<int32_t>& primitives) const override;

  int presses() const { return presses_; }
  // The buttons demonstration i of `seed` presses, in order.
  std::vector<int> PressOrder(uint64_t seed, int index) const;
  std::vector<Keypoint> PressKeypoints(const std::vector<int>& buttons) const;

 private:
  Lights(const ManipulationOptions& options, int presses);

  int presses_;
};

}  // namespace stitchlab::sim
