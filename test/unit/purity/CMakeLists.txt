# Item 6 of issue 16: the build keeps the firmware pure. Each test builds one probe of
# firmware/CMakeLists.txt (compiled like every firmware target): a firmware file that includes hal/ does not
# compile, and for that reason (the header is not found), while one that includes firmware/ does.
if(NOT TARGET robogame_purity_probe_hal)
  return()
endif()
add_test(NAME firmware_purity_refuses_hal_include
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target robogame_purity_probe_hal)
set_tests_properties(firmware_purity_refuses_hal_include PROPERTIES
                     LABELS "unit;host" RESOURCE_LOCK robogame_build_tree
                     PASS_REGULAR_EXPRESSION "hal/clock/monotonic_clock\\.hpp: No such file")
add_test(NAME firmware_purity_builds_firmware_include
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target robogame_purity_probe_firmware)
set_tests_properties(firmware_purity_builds_firmware_include PROPERTIES LABELS "unit;host"
                     RESOURCE_LOCK robogame_build_tree)
