# One helper per target kind, in the spirit of Abseil's absl_cc_library.
# Every project target gets the same warnings; system headers stay quiet.

set(MOTIONQ_WARNINGS -Wall -Wextra -Wpedantic -Wno-unused-parameter)

# MOTIONQ_SANITIZE=address,undefined instruments every target of the build folder (use a separate
# one: scripts/test.sh uses build-test/). UBSan findings abort, so ctest reports them as failures.
set(MOTIONQ_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list, e.g. address,undefined")
if(MOTIONQ_SANITIZE)
  add_compile_options(-fsanitize=${MOTIONQ_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=${MOTIONQ_SANITIZE})
endif()

# Test code (GoogleTest macros around calls into the libraries) costs far more to optimise under
# the sanitizers than to run: a sanitized build compiles it at -O0 (placed after the build type's
# -O1, so it wins), which about halves a test file's compile time; the suite still runs in about
# a minute. The code under test keeps the build type's level.
function(_motionq_test_code target)
  if(MOTIONQ_SANITIZE)
    target_compile_options(${target} PRIVATE -O0)
  endif()
endfunction()

# motionq_library(NAME SRCS ... DEPS ...): a static library motionq_NAME, alias motionq::NAME.
function(motionq_library name)
  cmake_parse_arguments(ARG "" "" "SRCS;DEPS" ${ARGN})
  add_library(motionq_${name} STATIC ${ARG_SRCS})
  add_library(motionq::${name} ALIAS motionq_${name})
  target_include_directories(motionq_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_options(motionq_${name} PRIVATE ${MOTIONQ_WARNINGS})
  target_link_libraries(motionq_${name} PUBLIC ${ARG_DEPS})
  if(CMAKE_CURRENT_SOURCE_DIR MATCHES "^${PROJECT_SOURCE_DIR}/tests(/|$)")
    _motionq_test_code(motionq_${name})
  endif()
endfunction()

# motionq_binary(NAME SRCS ... DEPS ...): an executable in build/bin.
function(motionq_binary name)
  cmake_parse_arguments(ARG "" "" "SRCS;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SRCS})
  target_compile_options(${name} PRIVATE ${MOTIONQ_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
endfunction()

# motionq_test(NAME SRCS ... DEPS ... [LABELS ...]): a GoogleTest binary registered with ctest.
function(motionq_test name)
  cmake_parse_arguments(ARG "" "" "SRCS;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SRCS})
  target_compile_options(${name} PRIVATE ${MOTIONQ_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    MOTIONQ_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    MOTIONQ_SHARED_DATA_DIR="${MOTIONQ_SHARED_DATA_DIR}"
    MOTIONQ_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
    MOTIONQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  _motionq_test_code(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

# motionq_benchmark(NAME SRCS ... DEPS ...): a Google Benchmark binary (not run by ctest).
function(motionq_benchmark name)
  cmake_parse_arguments(ARG "" "" "SRCS;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SRCS})
  target_compile_options(${name} PRIVATE ${MOTIONQ_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE
    MOTIONQ_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    MOTIONQ_SHARED_DATA_DIR="${MOTIONQ_SHARED_DATA_DIR}"
    MOTIONQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()
