# The cpp testee: speaks the conformance protocol (one JSON request per line on
# stdin, one reply per line on stdout) over the generated imc::imc library.
#   cmake -G Ninja -S conformance/testees/cpp -B BUILD -DIMC_DIR=<generated>/cpp
cmake_minimum_required(VERSION 3.16)
project(imc_testee LANGUAGES CXX)

set(IMC_DIR "" CACHE PATH "the generated C++ project (imcgen generate --backend cpp)")
if(NOT IMC_DIR)
  message(FATAL_ERROR "set IMC_DIR to the generated C++ project")
endif()
add_subdirectory(${IMC_DIR} imc)

add_executable(imc-testee testee.cpp)
target_link_libraries(imc-testee PRIVATE imc::imc)
# imc_describe_table.hpp, the list of message types the describe request walks
# (conformance/backends/cpp.py writes it); without it describe is refused.
set(IMC_TESTEE_DESCRIBE_DIR "" CACHE PATH "folder holding imc_describe_table.hpp")
if(IMC_TESTEE_DESCRIBE_DIR)
  target_include_directories(imc-testee PRIVATE ${IMC_TESTEE_DESCRIBE_DIR})
endif()
set_target_properties(imc-testee PROPERTIES CXX_EXTENSIONS OFF)

# The libFuzzer targets (clang only): -DIMC_TESTEE_FUZZ=ON builds imc-fuzz and imc-fuzz-framer;
# the library (and so imc-testee too) is then built with AddressSanitizer,
# UndefinedBehaviorSanitizer and the fuzzer's coverage instrumentation.
option(IMC_TESTEE_FUZZ "build imc-fuzz, the libFuzzer target (clang)" OFF)
if(IMC_TESTEE_FUZZ)
  # the sanitizers besides the fuzzer's own instrumentation; a long run may drop
  # address (about 3x the executions per second), keeping undefined
  set(IMC_FUZZ_SANITIZERS "address,undefined" CACHE STRING "sanitizers of the fuzz build")
  set(instrument -fsanitize=${IMC_FUZZ_SANITIZERS},fuzzer-no-link -fno-sanitize-recover=all)
  target_compile_options(imc PRIVATE ${instrument})
  target_link_options(imc INTERFACE ${instrument})
  add_executable(imc-fuzz fuzz.cpp)
  target_link_libraries(imc-fuzz PRIVATE imc::imc)
  target_compile_options(imc-fuzz PRIVATE ${instrument})
  target_link_options(imc-fuzz PRIVATE -fsanitize=fuzzer)
  set_target_properties(imc-fuzz PROPERTIES CXX_EXTENSIONS OFF)
  # imc-fuzz-framer: the framer (fuzz_framer.cpp), any bytes as a stream
  add_executable(imc-fuzz-framer fuzz_framer.cpp)
  target_link_libraries(imc-fuzz-framer PRIVATE imc::imc)
  target_compile_options(imc-fuzz-framer PRIVATE ${instrument})
  target_link_options(imc-fuzz-framer PRIVATE -fsanitize=fuzzer)
  set_target_properties(imc-fuzz-framer PROPERTIES CXX_EXTENSIONS OFF)
endif()
