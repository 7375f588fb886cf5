#pragma once

#include <cstdint>
#include <vector>

namespace stitchlab::sim {

// A state trajectory, row-major [length, state_dim]. A value type.
struct Trajectory {
  int state_dim = 0;
  std::vector<float> states;

  int length() const { return state_dim == 0 ? 0 : static_cast<int>(states.size()) / state_dim; }
  const float* state(int t) const { return states.data() + static_cast<size_t>(t) * state_dim; }
  void Append(const float* state) { states.insert(states.end(), state, state + state_dim); }
};

// What executing a plan (or a demonstration) produced in the simulator.
struct Rollout {
  Trajectory executed;
  bool survived = true;    // false: the agent was killed (e.g. stayed inside a maze block).
  bool succeeded = false;  // the task's goal was reached alive.
  // Maze tasks: the control step at which the agent entered the block it was killed in (the
  // first of the run of steps inside that killed it); -1 when it was not killed.
  int32_t fatal_entry_step = -1;
  std::vector<int32_t> primitives;  // sorted, unique primitive ids (see the task's docs).
  // Control steps that figures mark with a ring on the executed path: where a closed-loop
  // planner planned anew (0 first, not drawn), or where a chunked plan's chunks overlap.
  std::vector<int32_t> marked_steps;
  // Manipulation tasks: the scene at the end, for figures: per cube (x, y, z, up), where `up`
  // is the z component of its local z axis; and per button, whether its light is on.
  std::vector<float> final_cubes;
  std::vector<bool> final_lights;
};

}  // namespace stitchlab::sim
