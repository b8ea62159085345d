#!/usr/bin/env bash
# Fuzzes the case reader with libFuzzer (clang, Debian's clang and libclang-rt) for a
# bounded time: `tools/fuzz_case_reader.sh [SECONDS]` (default 60). Seeds: the built-in
# cases, the bad-input corpus and tests/data/fuzz. A crash is written to
# build-fuzz/crash-*; copy it to tests/data/fuzz/ (the test suite replays that folder
# through the reader) and fix the reader.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
out=build-fuzz
mkdir -p "$out/corpus"
cmake -DOUT="$out/builtin_cases.cpp" -DCASES_DIR="$PWD/cases" -P cmake/embed_cases.cmake
# The case reader needs the libraries core, geometry and io (their folders below, as in
# src/CMakeLists.txt): no drawing, so neither Cairo nor giflib.
sources=$(ls src/{boundary,case,geometry,io,linalg,neighbors,scheme}/*.cpp)
clang++ -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fopenmp -Iinclude -isystem /usr/include/eigen3 \
  -isystem /usr/include/hypre $(pkg-config --cflags tomlplusplus ompi-c) fuzz/case_reader_fuzz.cpp $sources \
  "$out/builtin_cases.cpp" $(pkg-config --libs tomlplusplus ompi-c) -lHYPRE -o "$out/case_reader_fuzz"
cp cases/*/case.toml tests/data/bad/*.toml "$out/corpus/" 2>/dev/null || true
cp tests/data/fuzz/* "$out/corpus/" 2>/dev/null || true
"$out/case_reader_fuzz" "$out/corpus" -max_total_time="$seconds" -max_len=4096 -artifact_prefix="$out/" \
  -print_final_stats=1
