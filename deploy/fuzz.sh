#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) in ./build-fuzz with clang, AddressSanitizer and UBSan,
# and runs each for SECONDS (default 30) from a seed corpus: the shipped sweep files and the
# bad-input corpus. A finding stops the run and leaves its input in build-fuzz/artifacts/.
#   deploy/fuzz.sh          # short run (deploy/test.sh uses 20 s per target)
#   deploy/fuzz.sh 3600     # an hour per target
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-30}"
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DSTITCHLAB_FUZZ=ON \
  -DSTITCHLAB_BUILD_TESTS=OFF -DSTITCHLAB_BUILD_BENCH=OFF > /dev/null
cmake --build build-fuzz -j "${STITCHLAB_JOBS:-2}" --target sweep_file_fuzzer blob_store_fuzzer
mkdir -p build-fuzz/corpus/sweep build-fuzz/corpus/blob build-fuzz/artifacts
cp docs/sweeps/*.yaml tests/testdata/*.yaml tests/testdata/bad/sweep/*.yaml build-fuzz/corpus/sweep/
printf '\x00\x10\x00\x00\x01' > build-fuzz/corpus/blob/small
printf '\x04\xff\xff\x10\x27\x01\x00' > build-fuzz/corpus/blob/multi-chunk
printf '\x07\x40\x9c' > build-fuzz/corpus/blob/corrupt
common=(-max_total_time="$seconds" -timeout=20 -rss_limit_mb=4096 -print_final_stats=1
        -artifact_prefix=build-fuzz/artifacts/)
echo "== fuzz: sweep_file_fuzzer, ${seconds} s"
build-fuzz/fuzz/sweep_file_fuzzer "${common[@]}" -max_len=8192 build-fuzz/corpus/sweep
echo "== fuzz: blob_store_fuzzer, ${seconds} s"
build-fuzz/fuzz/blob_store_fuzzer "${common[@]}" -max_len=64 build-fuzz/corpus/blob
