# libFuzzer targets (clang only): configure a separate tree with
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
#     -DSTITCHLAB_FUZZ=ON
# which compiles everything in that tree with AddressSanitizer, UBSan and fuzzer coverage;
# deploy/fuzz.sh builds and runs them.
foreach(target sweep_file_fuzzer blob_store_fuzzer)
  add_executable(${target} ${target}.cc)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(sweep_file_fuzzer PRIVATE stitchlab_sweep)
target_link_libraries(blob_store_fuzzer PRIVATE stitchlab_storage stitchlab_common)
