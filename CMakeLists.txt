cmake_minimum_required(VERSION 3.18...3.31)
project(edacsph LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(EDACSPH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(EDACSPH_NATIVE "Tune for the build machine (-march=native)" OFF)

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
target_compile_options(_core PRIVATE $<$<CONFIG:Release>:-O3> -Wall -Wextra)
target_compile_definitions(_core PRIVATE EIGEN_DONT_PARALLELIZE EIGEN_MPL2_ONLY)
if(EDACSPH_NATIVE)
  target_compile_options(_core PRIVATE -march=native)
endif()
if(EDACSPH_SANITIZE)
  target_compile_options(_core PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer -O1)
  target_link_options(_core PRIVATE -fsanitize=address,undefined)
endif()

install(TARGETS _core DESTINATION edacsph)
