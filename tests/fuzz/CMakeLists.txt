# libFuzzer targets, one per reader, one for the local repair and one for the decompose path (SEALDEC_FUZZ=ON, clang).
# tools/fuzz builds them with SEALDEC_SANITIZE="address;undefined" and runs each from the
# seed corpus in corpus/<name>/.
foreach(name off obj ply stl seg repair decompose)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE sealdec_parallel sealdec_io sealdec_core sealdec_core_internal)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  sealdec_warnings(fuzz_${name})
endforeach()
