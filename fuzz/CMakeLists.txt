# libFuzzer targets for every parser of untrusted input (clang only):
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DNNCD_FUZZ=ON
#   cmake --build build-fuzz --target fuzz_space_spec fuzz_state_csv
#   build-fuzz/bin/fuzz_state_csv fuzz/corpus/state_csv -max_total_time=30
# A target may throw nncd::InputError (a clear rejection); anything else,
# a crash, a leak or undefined behaviour is a bug.
# `fuzzers` builds every target below and only what they link (not, say,
# the NN factory that nothing here needs).
add_custom_target(fuzzers)
function(nncd_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  nncd_target_defaults(${name})
  add_dependencies(fuzzers ${name})
endfunction()

nncd_fuzzer(fuzz_space_spec nncd::space)
nncd_fuzzer(fuzz_state_csv nncd::io)
nncd_fuzzer(fuzz_omplapp_cfg nncd::io)
nncd_fuzzer(fuzz_poses nncd::scenario nncd_peers)
