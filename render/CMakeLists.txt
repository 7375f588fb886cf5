# Drawing: the canvas (a Cairo RGB image and its context), plot axes with nice ticks, and PNG
# output to a file or to bytes in memory. Every figure is drawn on it: charts (client/), maze
# and scene renders (sim/), receptive-field heat maps (worker/planner/analysis/). Cairo is
# looked up here, once.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo)
add_library(stitchlab_render
  axes.cc
  bar_chart.cc
  canvas.cc
  chart_checks.cc
  chart_frame.cc
  line_chart.cc
  png.cc
)
target_link_libraries(stitchlab_render PUBLIC stitchlab_common PkgConfig::CAIRO
  absl::status absl::strings absl::str_format)
