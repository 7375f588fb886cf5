# Tests of worker/study (the LibTorch job runners), included from tests/CMakeLists.txt.
stitchlab_test(study_test worker/study_test.cc)
target_link_libraries(study_test PRIVATE stitchlab_study stitchlab_sweep)
target_precompile_headers(study_test REUSE_FROM stitchlab_study)
stitchlab_test(closed_loop_test worker/closed_loop_test.cc)
target_link_libraries(closed_loop_test PRIVATE stitchlab_study stitchlab_sweep)
target_precompile_headers(closed_loop_test REUSE_FROM stitchlab_study)
