# Tests of worker/planner/models (and neighbours), included from tests/CMakeLists.txt. Use stitchlab_planner_test(NAME SOURCE).
