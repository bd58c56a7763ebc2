# find_package(imcgen CONFIG REQUIRED) for imcgen, the IMC code generator: defines
#
#   imc_generate(SPEC <IMC.xml> [OUT <dir>] [IMCGEN <command...>] [OPTIMIZE_FOR_SIZE])
#
# which generates the C++ codec of your own IMC.xml with imcgen when the project is
# configured, and again on every build after the spec changes (the spec is a
# configure dependency; imcgen rewrites only the files whose bytes change, so only
# what the edit changed recompiles), and adds it to the build as the target
# imc::imc. OUT defaults to ${CMAKE_CURRENT_BINARY_DIR}/imcgen; IMCGEN to the imcgen
# program installed beside this file's package (a venv's bin/), else on PATH.
# OPTIMIZE_FOR_SIZE builds the library with its option IMC_OPTIMIZE_FOR_SIZE
# (table-driven codecs: a third of the build, slower codecs).
#
# This folder ships inside the imcgen Python package; `imcgen --cmake-dir` prints
# it, for CMAKE_PREFIX_PATH or -Dimcgen_DIR=...:
#   cmake -S . -B build -Dimcgen_DIR="$(imcgen --cmake-dir)"

set(imcgen_CMAKE_DIR "${CMAKE_CURRENT_LIST_DIR}")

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
    # <prefix>/lib/pythonX.Y/site-packages/imcgen/_data/cmake -> <prefix>/bin
    get_filename_component(prefix "${imcgen_CMAKE_DIR}/../../../../../.." ABSOLUTE)
    find_program(IMC_IMCGEN_PROGRAM imcgen HINTS "${prefix}/bin" "${prefix}/Scripts" REQUIRED)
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
