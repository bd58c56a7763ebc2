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
set_target_properties(imc-testee PROPERTIES CXX_EXTENSIONS OFF)
