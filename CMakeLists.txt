cmake_minimum_required(VERSION 3.25)
project(robogame VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ROBOGAME_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ROBOGAME_BUILD_TESTS "Build the unit and rig tests" ON)
option(ROBOGAME_BUILD_BENCH "Build the benchmarks (needs Google Benchmark)" ON)
option(ROBOGAME_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
# Off for a plain `cmake -S . -B build`, so that a new compiler's false positive does not stop a user's
# build; every preset (and so CI) turns it on.
option(ROBOGAME_WERROR "Treat compiler warnings as errors" OFF)

# Every target of the project links this: the warning set is the same everywhere.
add_library(robogame_warnings INTERFACE)
target_compile_options(robogame_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                   -Wno-sign-conversion)
if(ROBOGAME_WERROR)
  target_compile_options(robogame_warnings INTERFACE -Werror)
endif()
if(ROBOGAME_SANITIZE)
  # float-cast-overflow is not part of "undefined" in GCC and Clang: a double of seconds beyond int64
  # nanoseconds (from_seconds) would pass unnoticed without it.
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

# Includes are spelt from the repository root: "firmware/core/vec2.hpp", "hal/urg/urg_driver.hpp".
include_directories(${PROJECT_SOURCE_DIR})

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(spdlog REQUIRED)
find_package(ZLIB REQUIRED)  # the gzip-compressed recordings (app/recordings/line_reader.cpp)
find_package(nlohmann_json 3.10 REQUIRED)  # header only: every JSON the project writes or reads (app/json)
find_package(Boost 1.74 REQUIRED)  # header only: Boost.Lockfree under hal/queue/spsc_queue.hpp
# Header-only, in /usr/share/cmake/CLI11 (the cross toolchain searches the host prefix too, PACKAGE BOTH).
find_package(CLI11 2.1 REQUIRED CONFIG)  # every command line (app/cli)
# System libraries found once here, as global imported targets every folder can link.
pkg_check_modules(TOMLPLUSPLUS REQUIRED IMPORTED_TARGET GLOBAL tomlplusplus)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET GLOBAL libsystemd)

if(ROBOGAME_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# robogame_add_test(NAME SOURCES... LIBS... [LABELS...]): one GoogleTest binary registered with CTest.
function(robogame_add_test name)
  if(NOT ROBOGAME_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main robogame_warnings)
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 60)
endfunction()

# robogame_add_bench(NAME SOURCES... LIBS...): one Google Benchmark binary (not a CTest test: numbers are
# printed, never asserted). Run it by hand or through scripts/bench.
function(robogame_add_bench name)
  if(NOT ROBOGAME_BUILD_BENCH)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  find_package(benchmark REQUIRED)
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark robogame_warnings)
  set_property(GLOBAL APPEND PROPERTY ROBOGAME_BENCHMARKS ${name})
endfunction()

# Adds every immediate subfolder of the current folder that has a CMakeLists.txt, so a new module is
# added by creating its folder, not by editing a shared list.
function(robogame_add_subfolders)
  file(GLOB children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT children)
  foreach(child ${children})
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
      add_subdirectory(${child})
    endif()
  endforeach()
endfunction()

add_subdirectory(firmware)
add_subdirectory(hal)
add_subdirectory(app)
if(ROBOGAME_BUILD_TESTS)
  add_subdirectory(test)
endif()

# Installation and the Debian package (cpack -G DEB in a build tree; scripts/package does it per preset).
install(TARGETS robogame robogame-tool RUNTIME DESTINATION bin COMPONENT robogame)
install(FILES README.md DESTINATION share/doc/robogame COMPONENT robogame)
add_subdirectory(config)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME robogame)
set(CPACK_PACKAGE_VENDOR "robogame")
set(CPACK_PACKAGE_CONTACT "robogame maintainers <robogame@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Adaptive ball-game controller for the FESTO Robotino")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "aarch64|arm64")
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE arm64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^arm")
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE armhf)
else()
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE amd64)
endif()
# Written out rather than computed by dpkg-shlibdeps, which does not work for every cross set-up;
# scripts/check-package checks that every library the binaries need is here. The C and C++ runtimes'
# minimum versions are the newest symbol versions the binaries use (GLIBC_2.35, GLIBCXX_3.4.29, GCC_4.5.0).
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libc6 (>= 2.35), libstdc++6 (>= 11), libgcc-s1 (>= 4.5), libserialport0, libspdlog1.10, libfmt9, libgpiod2, libtomlplusplus3, libsqlite3-0, libsystemd0, zlib1g, systemd")
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    "${PROJECT_SOURCE_DIR}/scripts/debian/postinst;${PROJECT_SOURCE_DIR}/scripts/debian/prerm;${PROJECT_SOURCE_DIR}/scripts/debian/conffiles")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_PACKAGE_FILE_NAME_SUFFIX "")
include(CPack)
