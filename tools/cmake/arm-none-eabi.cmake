# SPDX-License-Identifier: BSD-3-Clause
# tools/cmake/arm-none-eabi.cmake - CMake toolchain file: GNU Arm Embedded
# (arm-none-eabi-gcc, newlib) for a Cortex-M4F with hard float, as the
# Makefile builds the core (ARM_ARCH). Another prefix or directory:
# -DVIGIL_ARM_PREFIX=/opt/gcc-arm/bin/arm-none-eabi-
#   cmake -S . -B build/cm4 -DCMAKE_TOOLCHAIN_FILE=tools/cmake/arm-none-eabi.cmake
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR cortex-m4f)
set(VIGIL_ARM_PREFIX "arm-none-eabi-" CACHE STRING "prefix of the cross tools")
set(CMAKE_C_COMPILER "${VIGIL_ARM_PREFIX}gcc")
set(CMAKE_ASM_COMPILER "${VIGIL_ARM_PREFIX}gcc")
set(CMAKE_AR "${VIGIL_ARM_PREFIX}ar" CACHE FILEPATH "archiver")
set(CMAKE_RANLIB "${VIGIL_ARM_PREFIX}ranlib" CACHE FILEPATH "ranlib")
# No operating system to link a test program for: try a static library.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
set(CMAKE_C_FLAGS_INIT
    "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -ffunction-sections -fdata-sections")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-Wl,--gc-sections")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
