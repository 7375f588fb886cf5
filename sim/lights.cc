#include "sim/lights.h"

#include <algorithm>
#include <numeric>
#include <random>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "sim/seeding.h"

namespace stitchlab::sim {
namespace {

constexpr double kPitch = 0.06;
constexpr double kPanelTop = 0.02;
// The fingertips' bottom is this far below the gripper's point.
constexpr double kTipBelow = 0.015;
constexpr double kPressFraction = 0.8;

ManipulationScene Scene() {
  ManipulationScene scene;
  scene.home = {0, 0, 0.1, 0};
  scene.panel_top = kPanelTop;
  const double half = 2 * kPitch + 0.01;
  scene.slabs.push_back({0, 0, half, half, kPanelTop});
  for (int b = 0; b < Lights::kButtons; ++b) {
    scene.buttons.push_back({(b % 4 - 1.5) * kPitch, (1.5 - b / 4) * kPitch});
  }
  return scene;
}

}  // namespace

absl::StatusOr<Lights> Lights::Create(const ManipulationOptions& options, int presses) {
  STITCHLAB_RETURN_IF_ERROR(CheckManipulationOptions(options));
  if (presses < 1 || presses > kButtons) {
    return absl::InvalidArgumentError(
        absl::StrCat("task.presses: must be in [1, 16], got ", presses));
  }
  return Lights(options, presses);
}

Lights::Lights(const ManipulationOptions& options, int presses)
    : ManipulationTask(Scene(), options, 500), presses_(presses) {}

std::vector<int> Lights::PressOrder(uint64_t seed, int index) const {
  std::mt19937_64 rng(SplitMix(seed, 2 * static_cast<uint64_t>(index)));
  std::vector<int> buttons(kButtons);
  std::iota(buttons.begin(), buttons.end(), 0);
  std::shuffle(buttons.begin(), buttons.end(), rng);
  buttons.resize(presses_);
  return buttons;
}

std::vector<Keypoint> Lights::PressKeypoints(const std::vector<int>& buttons) const {
  const ManipulationScene& s = scene();
  const double cap_top = s.panel_top + s.button_travel + s.button_height;
  const double hover = cap_top + kTipBelow + 0.015;
  const double pressed = cap_top - kPressFraction * s.button_travel + kTipBelow;
  std::vector<Keypoint> k;
  for (int b : buttons) {
    const ButtonSpec& button = s.buttons[b];
    k.push_back({{button.x, button.y, hover, 0}, false});
    k.push_back({{button.x, button.y, pressed, 0}});
    k.push_back({{button.x, button.y, hover, 0}, false});
  }
  return k;
}

Demonstration Lights::DemonstrationAt(int index, uint64_t seed) const {
  const std::vector<int> order = PressOrder(seed, index);
  std::vector<int32_t> lit(order.begin(), order.end());
  std::sort(lit.begin(), lit.end());
  return {RunDemonstrator(PressKeypoints(order), SplitMix(seed, 2 * index + 1)), lit};
}

std::vector<int32_t> Lights::Primitives(const GripperWorld& world) const {
  std::vector<int32_t> on;
  for (int b = 0; b < world.button_count(); ++b) {
    if (world.light(b)) on.push_back(b);
  }
  return on;
}

bool Lights::Succeeded(const GripperWorld&, const std::vector<int32_t>& primitives) const {
  return static_cast<int>(primitives.size()) >= presses_;
}

}  // namespace stitchlab::sim
