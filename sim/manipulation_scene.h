#pragma once

#include <vector>

namespace stitchlab::sim {

// The Cartesian gripper's state, which is also a manipulation task's state vector: the point
// between the fingertips (metres, z up from the table top) and the gap between the fingers.
struct GripperState {
  double x = 0, y = 0, z = 0, opening = 0;
};

// How far the gripper may go and how fast: the controller caps each control step's motion, the
// world clamps the gripper into its workspace (its "joint limits").
struct GripperLimits {
  double max_step = 0.01;           // xyz motion per control step (0.5 m/s at 50 Hz).
  double max_opening_step = 0.004;  // finger gap change per control step.
  double max_opening = 0.08;
  double min_x = -0.35, max_x = 0.35, min_y = -0.35, max_y = 0.35;
  double min_z = 0.016, max_z = 0.4;  // min_z keeps the fingertips above the table.
};

// A dynamic cube resting on the table (or a slab) at the start of every episode.
struct CubeSpec {
  double x = 0, y = 0, z = 0;  // centre.
  double side = 0.04;
  int colour = 0;
};

// A static box standing on the table (a well plate, the lights panel).
struct SlabSpec {
  double x = 0, y = 0;
  double half_x = 0, half_y = 0, height = 0;
};

// A push button: a cap on a vertical spring above `panel_top`, latching its light on once
// pressed deeper than `latch_fraction` of its travel.
struct ButtonSpec {
  double x = 0, y = 0;
};

// An area marked on the table (Didactic's A and B): drawn, not simulated.
struct AreaSpec {
  double x = 0, y = 0, half_x = 0, half_y = 0;
};

// A manipulation task's immutable world description; GripperWorld builds the Bullet world of one
// episode from it.
struct ManipulationScene {
  GripperLimits gripper;
  GripperState home;  // where demonstrations start.
  std::vector<CubeSpec> cubes;
  std::vector<SlabSpec> slabs;
  std::vector<ButtonSpec> buttons;
  std::vector<AreaSpec> areas;
  double button_side = 0.03;
  double button_height = 0.012;
  double button_travel = 0.008;
  double button_latch_fraction = 0.6;
  double panel_top = 0;  // the slab top the buttons stand on.
};

}  // namespace stitchlab::sim
