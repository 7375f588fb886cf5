# Tests of worker/planner/diffusion (and neighbours), included from tests/CMakeLists.txt. Use stitchlab_planner_test(NAME SOURCE).
stitchlab_planner_test(diffusion_test worker/planner/diffusion_test.cc)
stitchlab_planner_test(train_test worker/planner/train_test.cc)
stitchlab_planner_test(windows_test worker/planner/windows_test.cc)
stitchlab_planner_test(fast_train_step_test worker/planner/fast_train_step_test.cc)
stitchlab_planner_test(chunked_sampling_test worker/planner/chunked_sampling_test.cc)
