cmake_minimum_required(VERSION 3.18...3.31)
project(edacsph LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(EDACSPH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# Code generation. The core is built for the build machine (-march=native: AVX2/AVX-512 and FMA
# where present) unless EDACSPH_NATIVE=OFF, e.g.
#   pip install . -C cmake.define.EDACSPH_NATIVE=OFF                (portable x86-64 baseline)
#   pip install . -C cmake.define.EDACSPH_ARCH=x86-64-v3            (any AVX2 machine)
# A native build runs only on machines with the build machine's instruction set.
#
# Floating point: -ffp-contract is always given explicitly (EDACSPH_FP_CONTRACT, default "fast"):
# "fast" lets the compiler fuse a*b+c into one FMA instruction where the target has it (fewer
# instructions and one rounding instead of two in every pair term); results then differ at the
# round-off level between machines with and without FMA. "off" fuses nothing, so every result is
# rounded exactly as the source is written and a native build gives bitwise the numbers of a
# portable one.
# Either way results are deterministic from run to run and identical for any thread count: every
# sum is formed in a fixed order per particle. There is no -ffast-math; the only other flags are
# -fno-math-errno (sqrt need not set errno, so it can be vectorised) and -fno-trapping-math
# (floating-point operations may be executed speculatively, so that branch-free selects
# vectorise); neither changes any computed value.
option(EDACSPH_NATIVE "Tune for the build machine (-march=native)" ON)
set(EDACSPH_ARCH "" CACHE STRING "Target instruction set for -march= (overrides EDACSPH_NATIVE), e.g. x86-64-v3")
set(EDACSPH_FP_CONTRACT "fast" CACHE STRING "-ffp-contract= mode: fast (FMA fusion, default) or off")
set_property(CACHE EDACSPH_FP_CONTRACT PROPERTY STRINGS off fast)

find_package(Python REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

# Eigen comes from the PyPI package cmeel-eigen (a build requirement): its headers live in a
# 'cmeel.prefix' folder somewhere on the build interpreter's sys.path.
execute_process(
  COMMAND "${Python_EXECUTABLE}" -c
    "import os,sys; print(next((os.path.join(p,'cmeel.prefix') for p in sys.path if os.path.isdir(os.path.join(p,'cmeel.prefix'))), ''))"
  OUTPUT_VARIABLE EDACSPH_CMEEL_PREFIX OUTPUT_STRIP_TRAILING_WHITESPACE)
find_package(Eigen3 3.3 CONFIG REQUIRED NO_MODULE HINTS "${EDACSPH_CMEEL_PREFIX}")
message(STATUS "edacsph: Eigen ${Eigen3_VERSION} from ${Eigen3_DIR}")

find_package(OpenMP COMPONENTS CXX)

# The compute core is header-only and knows nothing of Python.
add_library(edacsph_core INTERFACE)
target_include_directories(edacsph_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/cpp)
target_link_libraries(edacsph_core INTERFACE Eigen3::Eigen)
if(OpenMP_CXX_FOUND)
  target_link_libraries(edacsph_core INTERFACE OpenMP::OpenMP_CXX)
else()
  message(WARNING "edacsph: OpenMP not found, building a serial core")
endif()

file(GLOB EDACSPH_BINDINGS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/bindings/*.cpp)
python_add_library(_core MODULE ${EDACSPH_BINDINGS} WITH_SOABI)
target_link_libraries(_core PRIVATE edacsph_core pybind11::headers)
# Hidden symbols, as pybind11 asks of a module: calls between the core's functions are then direct
# (not through the PLT, as interposable exported symbols must be), and only the module's init
# function is exported.
set_target_properties(_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_options(_core PRIVATE $<$<CONFIG:Release>:-O3> -Wall -Wextra)
# EIGEN_DONT_VECTORIZE: Eigen's own SIMD code calls FMA intrinsics directly when the target has them,
# which -ffp-contract cannot switch off; the core only uses tiny fixed-size vectors, which the
# compiler vectorises itself where it pays.
target_compile_definitions(_core PRIVATE EIGEN_DONT_PARALLELIZE EIGEN_MPL2_ONLY EIGEN_DONT_VECTORIZE)
include(CheckCXXCompilerFlag)
if(EDACSPH_ARCH)
  set(EDACSPH_MARCH "-march=${EDACSPH_ARCH}")
elseif(EDACSPH_NATIVE)
  set(EDACSPH_MARCH "-march=native")
endif()
if(EDACSPH_MARCH)
  string(MAKE_C_IDENTIFIER "EDACSPH_HAVE${EDACSPH_MARCH}" EDACSPH_MARCH_OK)
  check_cxx_compiler_flag("${EDACSPH_MARCH}" ${EDACSPH_MARCH_OK})
  if(${EDACSPH_MARCH_OK})
    target_compile_options(_core PRIVATE ${EDACSPH_MARCH})
    # On AVX-512 targets GCC uses 256-bit vectors unless told otherwise; the row-wise pair loops
    # work in blocks of 8 float64 entries (cpp/core/sph/pair_loop.hpp), one 512-bit vector each,
    # so they run faster with 512-bit ones. No effect on other targets, nor on any result.
    check_cxx_compiler_flag("-mprefer-vector-width=512" EDACSPH_HAVE_PREFER_512)
    if(EDACSPH_HAVE_PREFER_512)
      target_compile_options(_core PRIVATE -mprefer-vector-width=512)
    endif()
  else()
    message(WARNING "edacsph: the compiler does not accept ${EDACSPH_MARCH}; building for its default target")
  endif()
endif()
if(NOT EDACSPH_FP_CONTRACT MATCHES "^(off|fast|on)$")
  message(FATAL_ERROR "EDACSPH_FP_CONTRACT must be off, on or fast, not '${EDACSPH_FP_CONTRACT}'")
endif()
target_compile_options(_core PRIVATE -ffp-contract=${EDACSPH_FP_CONTRACT} -fno-math-errno -fno-trapping-math)
message(STATUS "edacsph: ${EDACSPH_MARCH} -ffp-contract=${EDACSPH_FP_CONTRACT}")
if(EDACSPH_SANITIZE)
  target_compile_options(_core PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer -O1)
  target_link_options(_core PRIVATE -fsanitize=address,undefined)
endif()

install(TARGETS _core DESTINATION edacsph)
