# CMake toolchain file: sensornet for 64-bit ARM Linux (Raspberry Pi 3/4/5 on 64-bit
# Raspberry Pi OS or Debian 12 arm64) with Debian's cross compiler
# (crossbuild-essential-arm64) against a sysroot of arm64 Debian packages.
#
#   cmake -S . -B build-aarch64 -G Ninja -DCMAKE_TOOLCHAIN_FILE=deploy/cross/aarch64.cmake \
#         -DSENSORNET_SYSROOT=/abs/path/to/sysroot -DSENSORNET_SENSOR_ONLY=ON
#
# deploy/cross/build-aarch64.sh makes the sysroot (the arm64 .debs of sensor_node's
# dependencies, unpacked) and runs exactly this (docs/deploy.md). The sysroot may also be
# given as $SENSORNET_SYSROOT. Code generators (fastddsgen, idlc) are programs: they are
# found on the build host, never in the sysroot; libraries, headers and CMake packages
# only in the sysroot.

set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(SENSORNET_CROSS_TRIPLE aarch64-linux-gnu)

set(CMAKE_C_COMPILER ${SENSORNET_CROSS_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${SENSORNET_CROSS_TRIPLE}-g++)
set(CMAKE_LIBRARY_ARCHITECTURE ${SENSORNET_CROSS_TRIPLE})

if(NOT SENSORNET_SYSROOT AND DEFINED ENV{SENSORNET_SYSROOT})
  set(SENSORNET_SYSROOT "$ENV{SENSORNET_SYSROOT}")
endif()
if(NOT SENSORNET_SYSROOT)
  message(FATAL_ERROR "aarch64.cmake: set -DSENSORNET_SYSROOT=DIR (or $SENSORNET_SYSROOT) to an "
                      "arm64 sysroot (deploy/cross/build-aarch64.sh makes one)")
endif()
get_filename_component(SENSORNET_SYSROOT "${SENSORNET_SYSROOT}" ABSOLUTE)
if(NOT EXISTS "${SENSORNET_SYSROOT}/usr/include")
  message(FATAL_ERROR "aarch64.cmake: ${SENSORNET_SYSROOT} is not a sysroot (no usr/include)")
endif()
set(SENSORNET_SYSROOT "${SENSORNET_SYSROOT}" CACHE PATH "arm64 sysroot" FORCE)
# try_compile projects read this file again: hand them the sysroot too.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES SENSORNET_SYSROOT)

# The compiler's own C and C++ runtime (/usr/aarch64-linux-gnu) comes first, then the
# sysroot's /usr/include and /usr/lib/aarch64-linux-gnu (Debian's cross gcc searches both
# with --sysroot).
set(CMAKE_SYSROOT "${SENSORNET_SYSROOT}")
set(CMAKE_FIND_ROOT_PATH "${SENSORNET_SYSROOT}")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# pkg-config (pkg_check_modules) reads the sysroot's .pc files and prefixes their paths.
set(ENV{PKG_CONFIG_SYSROOT_DIR} "${SENSORNET_SYSROOT}")
set(ENV{PKG_CONFIG_LIBDIR}
    "${SENSORNET_SYSROOT}/usr/lib/${SENSORNET_CROSS_TRIPLE}/pkgconfig:${SENSORNET_SYSROOT}/usr/share/pkgconfig")
set(ENV{PKG_CONFIG_PATH} "")

# Running a target binary on the build host (try_run, tests): qemu-user with the sysroot.
find_program(SENSORNET_QEMU_AARCH64 qemu-aarch64)
if(SENSORNET_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR "${SENSORNET_QEMU_AARCH64};-L;${SENSORNET_SYSROOT}")
endif()
