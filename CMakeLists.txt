cmake_minimum_required(VERSION 3.25)
project(tessera VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(TESSERA_BUILD_TESTS "Build the Catch2 test suite" ON)
option(TESSERA_BUILD_APPS "Build the tessera command" ON)
option(TESSERA_FUZZ "Build the libFuzzer targets (clang; instruments everything)" OFF)
option(TESSERA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(TESSERA_SANITIZE OR TESSERA_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(TESSERA_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)
find_package(glm CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
# Image files: PNG and JPEG through CMake's own find modules (core/image_codecs.hpp says why not
# OpenImageIO, which only the tests use, as an independent reader and writer).
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)

# Identical arithmetic on every path: FMA contraction would make the SIMD and scalar paths differ.
# FP exceptions are never observed, so -fno-trapping-math lets GCC evaluate both sides of a select
# and vectorize branch-free lane loops; it changes no IEEE result.
set(TESSERA_FP_FLAGS -ffp-contract=off -fno-math-errno -fno-trapping-math)

add_subdirectory(core)
add_subdirectory(raster)
add_subdirectory(shading)
add_subdirectory(passes)
add_subdirectory(scenes)
if(TESSERA_BUILD_APPS)
  add_subdirectory(apps)
  add_subdirectory(bench)
endif()

# One umbrella target for users: tessera::tessera.
add_library(tessera INTERFACE)
add_library(tessera::tessera ALIAS tessera)
target_link_libraries(tessera INTERFACE tessera_core tessera_raster tessera_shading tessera_passes tessera_scenes)

include(cmake/install.cmake)

if(TESSERA_FUZZ)
  add_subdirectory(tests/fuzz)
elseif(TESSERA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
