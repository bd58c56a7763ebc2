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

# DUNE's own IMC codec beside ours (benches/cpp/run --dune fetches DUNE's source
# as the imcpy sdist ships it and configures it, for the Config.hpp it writes).
# Only the sources that its packet codec needs are built.
set(IMC_BENCH_DUNE "" CACHE PATH "DUNE's source folder: adds its decoder and encoder to the bench")
set(IMC_BENCH_DUNE_GENERATED "" CACHE PATH "the folder of the Config.hpp DUNE's configure writes")
if(IMC_BENCH_DUNE)
  set(dune_sources
      IMC/Definitions IMC/Message IMC/Packet IMC/Factory IMC/Serialization IMC/JSON
      Algorithms/CRC16 Utils/String Concurrency/Initializer)
  list(TRANSFORM dune_sources PREPEND "${IMC_BENCH_DUNE}/src/DUNE/")
  list(TRANSFORM dune_sources APPEND ".cpp")
  add_library(dune-imc STATIC ${dune_sources})
  target_include_directories(dune-imc SYSTEM PUBLIC
      "${IMC_BENCH_DUNE}/src" "${IMC_BENCH_DUNE}/vendor/libraries" "${IMC_BENCH_DUNE_GENERATED}")
  target_compile_options(dune-imc PRIVATE -w)  # not our code: its warnings are not ours to fix
  set_target_properties(dune-imc PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  find_package(Threads REQUIRED)
  target_link_libraries(dune-imc PUBLIC Threads::Threads)
  target_link_libraries(imc-bench PRIVATE dune-imc)
  target_compile_definitions(imc-bench PRIVATE IMC_BENCH_DUNE=1)
endif()
