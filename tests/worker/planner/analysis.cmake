# Tests of worker/planner/analysis, included from tests/CMakeLists.txt.
find_package(Torch REQUIRED)
stitchlab_planner_test(analysis_test worker/planner/analysis_test.cc)
stitchlab_planner_test(flop_count_test worker/planner/flop_count_test.cc)
