cmake_minimum_required(VERSION 3.18)
project(binsynth VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# No -march=native and no FMA contraction: the same source must give the same bytes on every
# x86-64 machine of a cluster, not only on the one that compiled it. -fno-math-errno changes no
# value: nothing reads errno after maths, and without it every sqrt carries a test and a
# branch to the C library (for the errno of a negative argument) on the path tracer's hot paths.
add_compile_options(-Wall -Wextra -Wno-unused-parameter -ffp-contract=off -fno-math-errno)

find_package(embree 3.13 REQUIRED)
find_package(TBB REQUIRED)
find_package(assimp REQUIRED)
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)  # header-only use, see assets/gltf_loader.cpp
# Debian 12's OpenImageIOConfig.cmake names files of packages it does not depend on (opencv
# headers, iconvert, Imath's Python module); locate the library directly instead.
find_path(OIIO_INCLUDE_DIR OpenImageIO/imageio.h REQUIRED)
find_library(OIIO_LIBRARY OpenImageIO REQUIRED)
find_library(OIIO_UTIL_LIBRARY OpenImageIO_Util REQUIRED)
add_library(binsynth_oiio INTERFACE)
target_include_directories(binsynth_oiio INTERFACE ${OIIO_INCLUDE_DIR})
target_link_libraries(binsynth_oiio INTERFACE ${OIIO_LIBRARY} ${OIIO_UTIL_LIBRARY})
find_package(yaml-cpp REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
# minizip (zlib's contrib): the stored zip entries of NumPy .npz files (codebook/npz_writer).
find_path(MINIZIP_INCLUDE_DIR zip.h PATH_SUFFIXES minizip REQUIRED)
find_library(MINIZIP_LIBRARY minizip REQUIRED)

# Debian's BulletConfig.cmake carries relative paths; use headers and libraries directly.
find_path(BULLET_INCLUDE_DIR btBulletDynamicsCommon.h PATH_SUFFIXES bullet REQUIRED)
find_library(BULLET_DYNAMICS BulletDynamics REQUIRED)
find_library(BULLET_COLLISION BulletCollision REQUIRED)
find_library(BULLET_LINEARMATH LinearMath REQUIRED)
set(BULLET_LIBRARIES ${BULLET_DYNAMICS} ${BULLET_COLLISION} ${BULLET_LINEARMATH})

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(BINSYNTH_SHARE_DIR "${CMAKE_SOURCE_DIR}" CACHE PATH
    "Folder holding materials/ and configs/ (the source tree by default)")

add_subdirectory(src)

# The Python bindings (src/python/, docs/python.md): Debian's pybind11 for Debian's python3.
option(BINSYNTH_BUILD_PYTHON "Build the Python module" ON)
if(BINSYNTH_BUILD_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)  # not a pyenv or venv python first on PATH
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python 3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(Python_FOUND AND pybind11_FOUND)
    add_subdirectory(src/python)
  else()
    message(WARNING "binsynth: no Python module (install python3-dev pybind11-dev, as scripts/setup does, or pass -DBINSYNTH_BUILD_PYTHON=OFF)")
    set(BINSYNTH_BUILD_PYTHON OFF)
  endif()
endif()

option(BINSYNTH_BUILD_TESTS "Build the tests" ON)
if(BINSYNTH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

option(BINSYNTH_BUILD_BENCH "Build the benchmarks" ON)
if(BINSYNTH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
