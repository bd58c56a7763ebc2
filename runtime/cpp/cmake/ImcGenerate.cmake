# imc_generate(SPEC <IMC.xml> [OUT <dir>] [IMCGEN <command...>] [OPTIMIZE_FOR_SIZE])
#
# Generates the C++ codec for your own IMC.xml with imcgen and adds it to the
# build as the target imc::imc (so do not also find_package(imc) in that
# project). The code is generated when the project is configured, and again
# on every build after the spec changes: the spec is a configure dependency,
# and imcgen rewrites only the files whose bytes change, so only what the edit
# changed recompiles. OUT defaults to ${CMAKE_CURRENT_BINARY_DIR}/imcgen;
# IMCGEN to the imcgen program found in ${IMCGEN_PROGRAM_HINTS} (which
# imcgenConfig.cmake sets to the bin/ beside its package), else on PATH.
# OPTIMIZE_FOR_SIZE builds the library with its option IMC_OPTIMIZE_FOR_SIZE
# (table-driven codecs: a third of the build, slower codecs).
#
# One file for both ways in: imcgen's CMake package (find_package(imcgen))
# includes it, and every generated C++ tree ships a copy as
# cmake/ImcGenerate.cmake.
function(imc_generate)
  set(size "${IMC_OPTIMIZE_FOR_SIZE}")  # the caller's value of the option, if any
  cmake_parse_arguments(IMC "OPTIMIZE_FOR_SIZE" "SPEC;OUT" "IMCGEN" ${ARGN})
  if(NOT IMC_SPEC)
    message(FATAL_ERROR "imc_generate: SPEC <IMC.xml> is required")
  endif()
  get_filename_component(spec "${IMC_SPEC}" ABSOLUTE)
  if(NOT IMC_OUT)
    set(IMC_OUT "${CMAKE_CURRENT_BINARY_DIR}/imcgen")
  endif()
  if(NOT IMC_IMCGEN)
    find_program(IMC_IMCGEN_PROGRAM imcgen HINTS ${IMCGEN_PROGRAM_HINTS} REQUIRED)
    set(IMC_IMCGEN "${IMC_IMCGEN_PROGRAM}")
  endif()
  execute_process(
    COMMAND ${IMC_IMCGEN} generate --spec "${spec}" --out "${IMC_OUT}" --backend cpp
    RESULT_VARIABLE status
    OUTPUT_VARIABLE output
    ERROR_VARIABLE output)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "imc_generate: imcgen failed on ${spec}:\n${output}")
  endif()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${spec}")
  # OPTIMIZE_FOR_SIZE turns the library's option of that name on (a variable of
  # this function's scope, which the library's option() takes: policy CMP0077);
  # without it the option keeps the caller's value.
  if(IMC_OPTIMIZE_FOR_SIZE)
    set(IMC_OPTIMIZE_FOR_SIZE ON)
  elseif(size STREQUAL "")
    unset(IMC_OPTIMIZE_FOR_SIZE)
  else()
    set(IMC_OPTIMIZE_FOR_SIZE "${size}")
  endif()
  add_subdirectory("${IMC_OUT}/cpp" "${CMAKE_CURRENT_BINARY_DIR}/imcgen-build")
endfunction()
