# find_package(imcgen CONFIG REQUIRED) for imcgen, the IMC code generator: defines
#
#   imc_generate(SPEC <IMC.xml> [OUT <dir>] [IMCGEN <command...>] [OPTIMIZE_FOR_SIZE])
#
# which generates the C++ codec of your own IMC.xml with imcgen when the project is
# configured, and again on every build after the spec changes, and adds it to the
# build as the target imc::imc (runtime/cpp/cmake/ImcGenerate.cmake, beside this
# folder, has the whole story). IMCGEN defaults to the imcgen program installed
# beside this file's package (a venv's bin/), else on PATH.
#
# This folder ships inside the imcgen Python package; `imcgen --cmake-dir` prints
# it, for CMAKE_PREFIX_PATH or -Dimcgen_DIR=...:
#   cmake -S . -B build -Dimcgen_DIR="$(imcgen --cmake-dir)"

set(imcgen_CMAKE_DIR "${CMAKE_CURRENT_LIST_DIR}")
# <prefix>/lib/pythonX.Y/site-packages/imcgen/_data/cmake -> <prefix>/bin
get_filename_component(_imcgen_prefix "${imcgen_CMAKE_DIR}/../../../../../.." ABSOLUTE)
set(IMCGEN_PROGRAM_HINTS "${_imcgen_prefix}/bin" "${_imcgen_prefix}/Scripts")
unset(_imcgen_prefix)
# the runtime/ folder is cmake/'s sibling both in a checkout and in the package (_data/)
include("${CMAKE_CURRENT_LIST_DIR}/../runtime/cpp/cmake/ImcGenerate.cmake")
