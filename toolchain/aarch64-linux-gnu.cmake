# Cross build for 64-bit ARM Linux with Debian's crossbuild-essential-arm64 and the -dev:arm64 packages.
# Tests run through qemu-user (package qemu-user) on the multiarch target libraries.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
# The loader and libc come from the multiarch packages (libc6:ARCH, pulled in by the -dev:ARCH libraries),
# not from /usr/aarch64-linux-gnu: the cross toolchain's loader is an older glibc build than the multiarch libc.so.6,
# and that pair hangs in pthread_create (a walk of the loader's stack cache list that never ends).
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64 -L /)
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig)
