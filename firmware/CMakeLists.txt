# The firmware sees only firmware/ (docs/ARCHITECTURE.md, "Rules that hold"). Its include root is a folder
# of the build tree that holds nothing but a link named "firmware" to this folder, in place of the
# repository root every other folder has: `#include "hal/..."` or `"app/..."` in a firmware file does not
# compile. test/unit/purity checks that the build refuses such a file.
set(ROBOGAME_FIRMWARE_INCLUDE_ROOT ${CMAKE_CURRENT_BINARY_DIR}/include_root)
file(MAKE_DIRECTORY ${ROBOGAME_FIRMWARE_INCLUDE_ROOT})
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${ROBOGAME_FIRMWARE_INCLUDE_ROOT}/firmware SYMBOLIC)
set_property(DIRECTORY PROPERTY INCLUDE_DIRECTORIES ${ROBOGAME_FIRMWARE_INCLUDE_ROOT})

robogame_add_subfolders()

# A firmware target links only firmware targets, Eigen and the warning set: checked when CMake runs, so
# that a drive library or the store linked into the core stops the configuration with its name.
function(robogame_firmware_targets dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub ${subdirs})
    robogame_firmware_targets(${sub} sub_targets)
    list(APPEND targets ${sub_targets})
  endforeach()
  set(${out} ${targets} PARENT_SCOPE)
endfunction()
robogame_firmware_targets(${CMAKE_CURRENT_SOURCE_DIR} firmware_targets)
foreach(target ${firmware_targets})
  get_target_property(type ${target} TYPE)
  set(libs)
  if(NOT type STREQUAL "INTERFACE_LIBRARY")
    get_target_property(libs ${target} LINK_LIBRARIES)
  endif()
  get_target_property(interface_libs ${target} INTERFACE_LINK_LIBRARIES)
  foreach(lib ${libs} ${interface_libs})
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" lib "${lib}")
    if(lib MATCHES "-NOTFOUND$" OR lib STREQUAL "robogame_warnings" OR lib STREQUAL "Eigen3::Eigen")
      continue()
    endif()
    if(NOT lib IN_LIST firmware_targets)
      message(FATAL_ERROR "firmware target ${target} links ${lib}, which is not firmware: the core links only "
                          "firmware/ targets and Eigen (docs/ARCHITECTURE.md)")
    endif()
  endforeach()
endforeach()

# Probes for test/unit/purity, built only by its tests: compiled exactly like every firmware target.
if(ROBOGAME_BUILD_TESTS)
  add_library(robogame_purity_probe_hal OBJECT EXCLUDE_FROM_ALL
              ${PROJECT_SOURCE_DIR}/test/unit/purity/probe_includes_hal.cpp)
  target_link_libraries(robogame_purity_probe_hal PRIVATE robogame_core robogame_warnings)
  add_library(robogame_purity_probe_firmware OBJECT EXCLUDE_FROM_ALL
              ${PROJECT_SOURCE_DIR}/test/unit/purity/probe_includes_firmware.cpp)
  target_link_libraries(robogame_purity_probe_firmware PRIVATE robogame_core robogame_warnings)
endif()
