# Tests of worker/planner/models (and neighbours), included from tests/CMakeLists.txt. Use stitchlab_planner_test(NAME SOURCE).
stitchlab_planner_test(models_test worker/planner/models_test.cc)
stitchlab_planner_test(fast_path_test worker/planner/fast_path_test.cc)
stitchlab_planner_test(fast_dit_test worker/planner/fast_dit_test.cc)
stitchlab_planner_test(fast_chi_unet_test worker/planner/fast_chi_unet_test.cc)
stitchlab_planner_test(chunked_models_test worker/planner/chunked_models_test.cc)
