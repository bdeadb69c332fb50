# The laser is a pty opened through libserialport: the pty shim is preloaded as in test/unit/urg
# (ROBOGAME_PTY_PRELOAD). Under qemu-user the preload goes to the emulated process only (QEMU_SET_ENV):
# LD_PRELOAD would be read by qemu's own loader too, which refuses the target's library with an error line.
if(CMAKE_CROSSCOMPILING)
  set(robot_devices_preload "QEMU_SET_ENV=LD_PRELOAD=${ROBOGAME_PTY_PRELOAD}")
else()
  set(robot_devices_preload "LD_PRELOAD=${ROBOGAME_PTY_PRELOAD}")
endif()
if(ROBOGAME_BUILD_TESTS)
  add_executable(robot_devices_test robot_devices_test.cpp)
  target_link_libraries(robot_devices_test PRIVATE robogame_service robogame_emu_drives robogame_emu_cup
                                                   robogame_urg_emulator robogame_logging robogame_alloc_counter GTest::gtest
                                                   GTest::gtest_main robogame_warnings)
  add_dependencies(robot_devices_test robogame_pty_shim)
  gtest_discover_tests(robot_devices_test PROPERTIES LABELS unit ENVIRONMENT "${robot_devices_preload}"
                       DISCOVERY_TIMEOUT 60)
endif()
add_test(NAME service_speaks_no_drive_protocol
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/service_speaks_no_drive_protocol.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(service_speaks_no_drive_protocol PROPERTIES LABELS "unit;host")
# The supervisor's lifecycle with fake devices (no emulator, no pty): a plain unit test.
robogame_add_test(device_supervisor_test SOURCES device_supervisor_test.cpp
                  LIBS robogame_service robogame_alloc_counter)
