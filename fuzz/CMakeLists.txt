# libFuzzer targets for the parsers of untrusted input (scripts/fuzz.sh builds and runs them).
# Built only with MOTIONQ_BUILD_FUZZERS=ON and clang, in a build folder of their own: the core
# library is instrumented for coverage and with ASan + UBSan here.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MOTIONQ_BUILD_FUZZERS needs clang (CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
endif()

set(MOTIONQ_FUZZ_SANITIZERS address,undefined)
target_compile_options(motionq_core PRIVATE
  -fsanitize=fuzzer-no-link,${MOTIONQ_FUZZ_SANITIZERS} -fno-sanitize-recover=undefined
  -fno-omit-frame-pointer)

# motionq_fuzzer(NAME): fuzz/NAME.cc linked with libFuzzer's main against motionq::core.
function(motionq_fuzzer name)
  add_executable(${name} ${name}.cc)
  target_compile_options(${name} PRIVATE ${MOTIONQ_WARNINGS}
    -fsanitize=fuzzer,${MOTIONQ_FUZZ_SANITIZERS} -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,${MOTIONQ_FUZZ_SANITIZERS})
  target_link_libraries(${name} PRIVATE motionq::core)
  target_compile_definitions(${name} PRIVATE
    MOTIONQ_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
endfunction()

motionq_fuzzer(asf_reader_fuzzer)
motionq_fuzzer(amc_reader_fuzzer)
motionq_fuzzer(bvh_reader_fuzzer)
motionq_fuzzer(codebook_file_fuzzer)
