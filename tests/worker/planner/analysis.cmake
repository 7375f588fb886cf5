# Tests of worker/planner/analysis, included from tests/CMakeLists.txt.
stitchlab_planner_test(analysis_test worker/planner/analysis_test.cc)
stitchlab_planner_test(flop_count_test worker/planner/flop_count_test.cc)
