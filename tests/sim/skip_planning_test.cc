// Skip planning (docs/spec.md §1): plans are generated every `skip` control steps and linearly
// interpolated back before execution. With a skip no longer than the demonstrator's dwell, a
// down-sampled demonstration still grasps, places and presses what it did: a model that learns
// such plans can succeed, and the controller and interpolation lose nothing.
#include <gtest/gtest.h>

#include "sim/block_stack.h"
#include "sim/lights.h"
#include "sim/well_plate.h"

namespace stitchlab::sim {
namespace {

// States 0, skip, 2·skip, … of `t`, linearly interpolated back to full rate.
Trajectory DownAndUp(const Trajectory& t, int skip) {
  Trajectory low{t.state_dim, {}};
  for (int i = 0; i < t.length(); i += skip) low.Append(t.state(i));
  Trajectory out{t.state_dim, {}};
  std::vector<float> s(t.state_dim);
  for (int j = 0; j + 1 < low.length(); ++j) {
    for (int r = 0; r < skip; ++r) {
      for (int d = 0; d < t.state_dim; ++d) {
        s[d] = low.state(j)[d] + (low.state(j + 1)[d] - low.state(j)[d]) * r / skip;
      }
      out.Append(s.data());
    }
  }
  out.Append(low.state(low.length() - 1));
  return out;
}

void ExpectSurvivesSkip(const ManipulationTask& task, int skip, bool should_succeed) {
  int matched = 0;
  const std::vector<Demonstration> demos = task.Demonstrate(3, 2);
  for (const Demonstration& demo : demos) {
    matched += task.Execute(DownAndUp(demo.rollout.executed, skip)).primitives == demo.described;
  }
  if (should_succeed) {
    EXPECT_EQ(matched, 3) << task.name() << " at skip " << skip;
  } else {
    EXPECT_LT(matched, 3) << task.name() << " at skip " << skip;
  }
}

TEST(ManipulationSkipPlanningTest, DemonstrationsSurviveASkipUpToTheDwell) {
  const int dwell = ManipulationOptions{}.dwell_steps;
  ExpectSurvivesSkip(*BlockStack::Create({}), dwell, true);
  ExpectSurvivesSkip(*WellPlate::Create({}), dwell, true);
  ExpectSurvivesSkip(*Lights::Create({}), dwell, true);
  // Twice the dwell loses presses; a longer dwell brings them back.
  ExpectSurvivesSkip(*Lights::Create({}), 2 * dwell, false);
  ManipulationOptions longer;
  longer.dwell_steps = 2 * dwell;
  ExpectSurvivesSkip(*Lights::Create(longer), 2 * dwell, true);
}

}  // namespace
}  // namespace stitchlab::sim
