# Cross toolchain for the K-Team KoreBot: Intel XScale PXA255 (ARMv5TE, no FPU).
#
# Default: Debian's arm-linux-gnueabi gcc (package g++-arm-linux-gnueabi).
# Another gnueabi toolchain (one built for an older robot kernel, say) is chosen
# by prefix:   cmake -DKOREVO_CROSS_PREFIX=/opt/x-tools/bin/arm-unknown-linux-gnueabi- ...
# Binaries link statically, so the robot needs no matching C library; ctest runs
# them under `qemu-arm -cpu pxa255`, which rejects anything newer than ARMv5TE.

set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR armv5te)

set(KOREVO_CROSS_PREFIX "arm-linux-gnueabi-" CACHE STRING "Prefix of the cross compiler's tools")
set(KOREVO_QEMU "qemu-arm" CACHE STRING "User-mode emulator used to run ARM binaries on the host")

set(CMAKE_C_COMPILER ${KOREVO_CROSS_PREFIX}gcc)
set(CMAKE_CXX_COMPILER ${KOREVO_CROSS_PREFIX}g++)
set(CMAKE_AR ${KOREVO_CROSS_PREFIX}ar CACHE FILEPATH "")
set(CMAKE_RANLIB ${KOREVO_CROSS_PREFIX}ranlib CACHE FILEPATH "")
set(CMAKE_STRIP ${KOREVO_CROSS_PREFIX}strip CACHE FILEPATH "")
set(CMAKE_NM ${KOREVO_CROSS_PREFIX}nm CACHE FILEPATH "")

set(CMAKE_C_FLAGS_INIT "-march=armv5te -mtune=xscale -mfloat-abi=soft -marm")
set(CMAKE_CXX_FLAGS_INIT "-march=armv5te -mtune=xscale -mfloat-abi=soft -marm")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-static")

set(CMAKE_CROSSCOMPILING_EMULATOR ${KOREVO_QEMU};-cpu;pxa255)

# Never pick up the host's libraries or headers.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
