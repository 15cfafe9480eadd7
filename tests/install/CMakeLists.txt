# SPDX-License-Identifier: BSD-3-Clause
# tests/install/CMakeLists.txt - the consumer program (consumer.c) as a
# CMake project outside the Vigil tree would build it (make test-install).
#   VIGIL_VIA=config      find_package(vigil) of an installed package
#   VIGIL_VIA=pkg-config  pkg_check_modules(vigil) of an installed package
#   VIGIL_VIA=source      add_subdirectory(VIGIL_SOURCE_DIR): the core built
#                         from source with this project's toolchain
# Cross-compiled (a toolchain file for Cortex-M4F), the program is a
# semihosting image for QEMU mps2-an386, with the startup code and linker
# script of the Vigil test runner (VIGIL_SOURCE_DIR/firmware/target/runner).
cmake_minimum_required(VERSION 3.13)
project(vigil_consumer C)
set(VIGIL_VIA config CACHE STRING "config, pkg-config or source")
set(VIGIL_SOURCE_DIR "${CMAKE_CURRENT_LIST_DIR}/../.." CACHE PATH "the Vigil tree")

add_executable(consumer consumer.c)
set_target_properties(consumer PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(consumer PRIVATE -Wall -Wextra -Werror)

if(VIGIL_VIA STREQUAL "config")
  find_package(vigil 0.4 REQUIRED CONFIG)
  if(CMAKE_CROSSCOMPILING)
    target_link_libraries(consumer PRIVATE vigil::vigil-cortex-m4f)
  else()
    target_link_libraries(consumer PRIVATE vigil::vigil)
  endif()
  message(STATUS "vigil ${vigil_VERSION} from ${vigil_DIR}")
elseif(VIGIL_VIA STREQUAL "pkg-config")
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(VIGIL REQUIRED IMPORTED_TARGET vigil>=0.4)
  target_link_libraries(consumer PRIVATE PkgConfig::VIGIL)
  message(STATUS "vigil ${VIGIL_VERSION} from pkg-config (${VIGIL_LIBRARY_DIRS})")
elseif(VIGIL_VIA STREQUAL "source")
  add_subdirectory("${VIGIL_SOURCE_DIR}" vigil)
  target_link_libraries(consumer PRIVATE vigil)
else()
  message(FATAL_ERROR "VIGIL_VIA: config, pkg-config or source, not '${VIGIL_VIA}'")
endif()

if(CMAKE_CROSSCOMPILING)
  set(_runner "${VIGIL_SOURCE_DIR}/firmware/target/runner")
  target_sources(consumer PRIVATE "${_runner}/startup.c")
  target_link_options(consumer PRIVATE --specs=rdimon.specs "-T${_runner}/mps2.ld"
                      -Wl,--no-warn-rwx-segments)
  set_target_properties(consumer PROPERTIES SUFFIX .elf)
endif()
