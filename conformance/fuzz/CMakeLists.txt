# libFuzzer targets (clang only): configure with
#   CC=clang CXX=clang++ cmake -DVDPM_BUILD_FUZZERS=ON ...
# scripts/fuzz.sh builds them, makes a seed corpus and runs them.
foreach(target fuzz_container fuzz_stream fuzz_layer fuzz_base fuzz_mesh_read)
  add_executable(${target} ${target}.cc)
  target_link_libraries(${target} PRIVATE vdpm_codec)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
