# Tests of worker/planner/models (and neighbours), included from tests/CMakeLists.txt. Use stitchlab_planner_test(NAME SOURCE).
# Torch's imported targets are directory-scoped (found in worker/planner); the planner tests link
# them through stitchlab_planner, so this directory needs them too.
find_package(Torch REQUIRED)
stitchlab_planner_test(models_test worker/planner/models_test.cc)
stitchlab_planner_test(fast_path_test worker/planner/fast_path_test.cc)
