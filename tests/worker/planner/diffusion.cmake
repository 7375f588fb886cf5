# Tests of worker/planner/diffusion (and neighbours), included from tests/CMakeLists.txt. Use stitchlab_planner_test(NAME SOURCE).
