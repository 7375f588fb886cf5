#pragma once

#include <string>
#include <vector>

#include "sim/trajectory.h"

namespace stitchlab::sim {

// The colour rollout groups are drawn in (RGB, 0..1), cycling through a qualitative palette.
struct Rgb {
  double r, g, b;
};
Rgb GroupColour(int group);

// What a figure of rollouts shows, whatever the task draws them over (maze_render.h,
// scene_render.h): rollout i in the colour of group groups[i] (successful ones solid, failed
// ones dashed), with a title and a legend.
struct RolloutFigure {
  std::string title;
  std::vector<Rollout> rollouts;
  std::vector<std::string> legend;  // optional, one entry per rollout group.
  std::vector<int> groups;          // rollout i is drawn in the colour of group groups[i].
  std::vector<Rgb> colours;         // optional: group g's colour, replacing GroupColour(g).
};

// Group g's colour in `figure`: its own colour if it names one, else GroupColour(g).
Rgb FigureColour(const RolloutFigure& figure, int group);

}  // namespace stitchlab::sim
