#pragma once

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "sim/maze.h"

namespace stitchlab::sim {

// The colour rollout groups are drawn in (RGB, 0..1), cycling through a qualitative palette.
struct Rgb {
  double r, g, b;
};
Rgb GroupColour(int group);

struct MazeFigure {
  std::string title;
  int pixels = 800;  // width and height of the maze area.
  // Rollouts to draw, each in its own colour (successful ones solid, failed ones dashed).
  std::vector<Rollout> rollouts;
  std::vector<std::string> legend;  // optional, one entry per rollout group below.
  std::vector<int> groups;          // rollout i is drawn in the colour of group groups[i].
  std::vector<Rgb> colours;         // optional: group g's colour, replacing GroupColour(g).
};

// Writes a PNG of the maze from above: blocks, intersections, start (green) and goal (red)
// markers, and the rollouts, with a title and a legend. Returns the error Cairo reported.
absl::Status RenderMazePng(const Maze& maze, const MazeFigure& figure, const std::string& path);

}  // namespace stitchlab::sim
