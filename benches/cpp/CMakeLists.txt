# The cpp benchmark over the generated imc::imc (benches/cpp/run drives it).
#   cmake -G Ninja -S benches/cpp -B BUILD -DIMC_DIR=<generated>/cpp -DCMAKE_BUILD_TYPE=Release
cmake_minimum_required(VERSION 3.16)
project(imc_bench LANGUAGES CXX)

set(IMC_DIR "" CACHE PATH "the generated C++ project for a spec with EstimatedState and TrexPlan")
if(NOT IMC_DIR)
  message(FATAL_ERROR "set IMC_DIR to the generated C++ project")
endif()
add_subdirectory(${IMC_DIR} imc)

add_executable(imc-bench bench.cpp)
target_link_libraries(imc-bench PRIVATE imc::imc)
set_target_properties(imc-bench PROPERTIES CXX_EXTENSIONS OFF)
target_compile_definitions(imc-bench PRIVATE IMC_BENCH_CASES="${CMAKE_CURRENT_SOURCE_DIR}/../cases")
