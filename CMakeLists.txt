# SPDX-License-Identifier: BSD-3-Clause
# CMakeLists.txt - the Vigil core as a static library, for CMake-based
# firmware (STM32Cube, ESP-IDF, Zephyr-style projects) and hosts. The top
# Makefile stays the entry point for everything else (tests, harness,
# benchmarks); this file builds the core only.
#
#   add_subdirectory(path/to/vigil vigil)        in a firmware's CMakeLists.txt
#   target_link_libraries(app PRIVATE vigil)     (or vigil::vigil)
#
#   cmake -S . -B build/cmake -DCMAKE_TOOLCHAIN_FILE=tools/cmake/arm-none-eabi.cmake
#   cmake --build build/cmake && cmake --install build/cmake --prefix /opt/vigil
#
# Options (cache variables):
#   VIGIL_LIMITS        compile-time limits of include/vigil/config.h as a
#                       list of NAME=VALUE ("VIGIL_GRID_MAX_W=64;VIGIL_GRID_MAX_H=64"):
#                       public compile definitions, so every target that
#                       links vigil compiles with the same limits
#   VIGIL_LIBRARY_NAME  the library's name: lib<name>.a and, installed,
#                       the target vigil::<name> (make install names the
#                       Cortex-M4F build vigil-cortex-m4f)
#   VIGIL_INSTALL       install() rules (on when this is the top project)
# The compiler and the target flags come from the toolchain file
# (CMAKE_TOOLCHAIN_FILE); tools/cmake/arm-none-eabi.cmake is one for a
# Cortex-M4F with hard float. The install has make install's layout: the
# headers in include/vigil/ with the generated limits_installed.h,
# lib/lib<name>.a, lib/pkgconfig/<name>.pc, lib/cmake/vigil/.
cmake_minimum_required(VERSION 3.13)

file(STRINGS "${CMAKE_CURRENT_LIST_DIR}/include/vigil/version.h" _vigil_v
     REGEX "^#define VIGIL_VERSION_(MAJOR|MINOR|PATCH) [0-9]+$")
string(REGEX REPLACE "[^;]*VIGIL_VERSION_[A-Z]+ ([0-9]+)" "\\1" _vigil_v "${_vigil_v}")
string(REPLACE ";" "." _vigil_v "${_vigil_v}")
project(vigil VERSION ${_vigil_v} LANGUAGES C)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(_vigil_top ON)
else()
  set(_vigil_top OFF)
endif()
set(VIGIL_LIMITS "" CACHE STRING
    "compile-time limits, NAME=VALUE;... (e.g. VIGIL_GRID_MAX_W=64;VIGIL_GRID_MAX_H=64)")
set(VIGIL_LIBRARY_NAME vigil CACHE STRING "library name: lib<name>.a, vigil::<name> installed")
option(VIGIL_INSTALL "install() rules for the core" ${_vigil_top})
if(_vigil_top AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "build type" FORCE)
endif()

# The core: every .c under firmware/ except firmware/target/ (the list
# firmware/vigil.mk gives a make-based firmware).
file(GLOB_RECURSE VIGIL_SOURCES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/firmware/*.c")
list(FILTER VIGIL_SOURCES EXCLUDE REGEX "/firmware/target/")
list(SORT VIGIL_SOURCES)

add_library(vigil STATIC ${VIGIL_SOURCES})
add_library(vigil::vigil ALIAS vigil)
set_target_properties(vigil PROPERTIES
  C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
  OUTPUT_NAME ${VIGIL_LIBRARY_NAME} EXPORT_NAME ${VIGIL_LIBRARY_NAME})
target_include_directories(vigil PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_definitions(vigil PUBLIC ${VIGIL_LIMITS} $<INSTALL_INTERFACE:VIGIL_INSTALLED>)
# Required: no fused multiply-add (results bit for bit the same on every
# compiler and target), math functions that leave errno alone. Warnings
# and optimisation are the firmware's choice (the Makefile's strict set:
# CORE_WARN).
target_compile_options(vigil PRIVATE
  $<$<C_COMPILER_ID:GNU,Clang,AppleClang>:-ffp-contract=off -fno-math-errno>)
if(NOT MSVC)
  target_link_libraries(vigil PUBLIC m)
endif()

if(VIGIL_INSTALL)
  set(_vigil_gen "${PROJECT_BINARY_DIR}/vigil-install")
  # The limits the library is built with, pinned (tools/scripts/limits-header.sh).
  set(_vigil_defs "")
  foreach(_d IN LISTS VIGIL_LIMITS)
    list(APPEND _vigil_defs "-D${_d}")
  endforeach()
  file(GLOB _vigil_headers "${PROJECT_SOURCE_DIR}/include/vigil/*.h")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_vigil_headers}
               "${PROJECT_SOURCE_DIR}/tools/scripts/limits-header.sh")
  file(MAKE_DIRECTORY "${_vigil_gen}/include/vigil")
  execute_process(
    COMMAND sh "${PROJECT_SOURCE_DIR}/tools/scripts/limits-header.sh"
            "${PROJECT_SOURCE_DIR}/include" "${CMAKE_C_COMPILER}" ${_vigil_defs}
    OUTPUT_FILE "${_vigil_gen}/include/vigil/limits_installed.h"
    RESULT_VARIABLE _vigil_rc)
  if(NOT _vigil_rc EQUAL 0)
    message(FATAL_ERROR "vigil: could not write limits_installed.h (${_vigil_rc})")
  endif()

  # The templates make install uses too (tools/cmake/).
  set(VERSION ${PROJECT_VERSION})
  set(PREFIX ${CMAKE_INSTALL_PREFIX})
  set(NAME ${VIGIL_LIBRARY_NAME})
  set(DESCRIPTION "Vigil swarm coverage and patrolling core (${CMAKE_SYSTEM_PROCESSOR})")
  string(REPLACE ";" " " CFLAGS "-DVIGIL_INSTALLED;${_vigil_defs}")
  string(STRIP "${CFLAGS}" CFLAGS)
  configure_file(tools/cmake/vigil.pc.in "${_vigil_gen}/${VIGIL_LIBRARY_NAME}.pc" @ONLY)
  configure_file(tools/cmake/vigilConfig.cmake.in "${_vigil_gen}/vigilConfig.cmake" @ONLY)
  configure_file(tools/cmake/vigilConfigVersion.cmake.in
                 "${_vigil_gen}/vigilConfigVersion.cmake" @ONLY)

  install(FILES ${_vigil_headers} "${_vigil_gen}/include/vigil/limits_installed.h"
          DESTINATION include/vigil)
  install(TARGETS vigil EXPORT vigil-targets ARCHIVE DESTINATION lib)
  install(EXPORT vigil-targets FILE ${VIGIL_LIBRARY_NAME}-targets.cmake
          NAMESPACE vigil:: DESTINATION lib/cmake/vigil)
  install(FILES "${_vigil_gen}/vigilConfig.cmake" "${_vigil_gen}/vigilConfigVersion.cmake"
          DESTINATION lib/cmake/vigil)
  install(FILES "${_vigil_gen}/${VIGIL_LIBRARY_NAME}.pc" DESTINATION lib/pkgconfig)
endif()
