#include "sim/didactic.h"

#include <cmath>

#include "common/status_macros.h"
#include "sim/seeding.h"

namespace stitchlab::sim {
namespace {

constexpr double kSide = 0.04;
constexpr double kAreaX = 0.2;
constexpr double kAreaHalf = 0.06;
constexpr double kHigh = 0.1;
constexpr double kDrop = 0.003;
constexpr double kOpen = 0.08;
// Where the cubes start and where the in-area demonstrations put them (x; y = 0).
constexpr double kCubeA = -0.23, kPlaceA = -0.17, kCubeB = 0.17, kPlaceB = 0.23;

ManipulationScene Scene() {
  ManipulationScene scene;
  scene.gripper.max_opening = kOpen;
  scene.home = {-kAreaX, 0, kHigh, kOpen};
  scene.areas.push_back({-kAreaX, 0, kAreaHalf, kAreaHalf});
  scene.areas.push_back({kAreaX, 0, kAreaHalf, kAreaHalf});
  scene.cubes.push_back({kCubeA, 0, kSide / 2, kSide, 0});
  scene.cubes.push_back({kCubeB, 0, kSide / 2, kSide, 1});
  return scene;
}

std::vector<Keypoint> PickPlace(double from, double to) {
  const double rest = kSide / 2;
  return {{{from, 0, kHigh, kOpen}, false}, {{from, 0, rest, kOpen}},   {{from, 0, rest, 0}},
          {{from, 0, kHigh, 0}, false},     {{to, 0, kHigh, 0}, false}, {{to, 0, rest + kDrop, 0}},
          {{to, 0, rest + kDrop, kOpen}},   {{to, 0, kHigh, kOpen}}};
}

}  // namespace

absl::StatusOr<Didactic> Didactic::Create(const ManipulationOptions& options) {
  STITCHLAB_RETURN_IF_ERROR(CheckManipulationOptions(options));
  return Didactic(options);
}

Didactic::Didactic(const ManipulationOptions& options) : ManipulationTask(Scene(), options, 300) {}

GripperState Didactic::above_a() const { return {-kAreaX, 0, kHigh, kOpen}; }
GripperState Didactic::above_b() const { return {kAreaX, 0, kHigh, kOpen}; }

std::vector<Keypoint> Didactic::PickInAPlaceInB() const {
  std::vector<Keypoint> k = PickPlace(kCubeA, kPlaceB);
  k.push_back({above_b()});
  return k;
}

Demonstration Didactic::DemonstrationAt(int index, uint64_t seed) const {
  const uint64_t noise = SplitMix(seed, index + 1);
  switch (index % 3) {
    case 0: {  // inside A, back above A.
      std::vector<Keypoint> k = PickPlace(kCubeA, kPlaceA);
      k.push_back({above_a()});
      return {RunDemonstrator(k, noise, above_a()), {}};
    }
    case 1: {  // inside B, back above B.
      std::vector<Keypoint> k = PickPlace(kCubeB, kPlaceB);
      k.push_back({above_b()});
      return {RunDemonstrator(k, noise, above_b()), {}};
    }
    default:  // from above A to above B, empty-handed.
      return {RunDemonstrator({{above_b()}}, noise, above_a()), {}};
  }
}

bool Didactic::RestsIn(const GripperWorld& world, int cube, int area) const {
  const CubePose pose = world.cube(cube);
  const AreaSpec& a = scene().areas[area];
  return pose.up > 0.9 && std::abs(pose.x - a.x) <= a.half_x &&
         std::abs(pose.y - a.y) <= a.half_y && std::abs(pose.z - kSide / 2) <= kSide / 4 &&
         world.held() != cube;
}

bool Didactic::Succeeded(const GripperWorld& world, const std::vector<int32_t>&) const {
  return RestsIn(world, 0, 1);
}

}  // namespace stitchlab::sim
