# Sources of worker/planner/fast (the fast path: oneDNN convolutions and fused element-wise
# passes), added to stitchlab_planner; only the planner library sees these headers.
target_sources(stitchlab_planner PRIVATE onednn_conv.cc fused_ops.cc group_norm_mish.cc
  fused_update.cc fast_eqnet.cc unet_blocks.cc fast_unet.cc fast_chi_unet.cc time_major_conv.cc dense.cc
  attention.cc fast_dit.cc)
# -O3 for the row kernels' vectorisation (the target_clones of simd_math.h pick the ISA);
# -fopenmp-simd for their `omp simd` reductions, without OpenMP's runtime. Other flags than the
# precompiled header's, so those files parse their headers themselves.
set_source_files_properties(fused_ops.cc group_norm_mish.cc TARGET_DIRECTORY stitchlab_planner
  PROPERTIES
  COMPILE_OPTIONS "-O3;-fopenmp-simd"
  SKIP_PRECOMPILE_HEADERS ON)
# The optimiser pass: also -fno-math-errno, so that its square roots vectorise.
set_source_files_properties(fused_update.cc TARGET_DIRECTORY stitchlab_planner PROPERTIES
  COMPILE_OPTIONS "-O3;-fopenmp-simd;-fno-math-errno"
  SKIP_PRECOMPILE_HEADERS ON)
# Debian's LibTorch runs on the system oneDNN (libdnnl.so.2); the fast path calls the same one.
target_link_libraries(stitchlab_planner PRIVATE dnnl)
