# The clock mapping is pure: a plain unit test.
robogame_add_test(urg_clock_test SOURCES clock_mapper_test.cpp LIBS robogame_urg)

# The emulator's scene from a recording of the repository (test/data/laser/README.md); no pty.
robogame_add_test(urg_scene_test SOURCES laser_csv_scene_test.cpp LIBS robogame_urg_emulator)
if(TARGET urg_scene_test)
  target_compile_definitions(urg_scene_test PRIVATE ROBOGAME_LASER_DATA_DIR="${PROJECT_SOURCE_DIR}/test/data/laser")
endif()

# The driver against the URG-04LX emulator over a real pty, through libserialport: needs the pty shim
# preloaded (app/robogame-rig/emulators/urg/pty_shim.c; with ASan its runtime must come first, which
# ROBOGAME_PTY_PRELOAD does). Labelled `rig`.
if(ROBOGAME_BUILD_TESTS)
  add_executable(urg_driver_test urg_driver_test.cpp)
  target_link_libraries(urg_driver_test PRIVATE robogame_urg robogame_urg_emulator GTest::gtest GTest::gtest_main
                                                robogame_warnings)
  add_dependencies(urg_driver_test robogame_pty_shim)
  gtest_discover_tests(urg_driver_test PROPERTIES LABELS rig ENVIRONMENT "LD_PRELOAD=${ROBOGAME_PTY_PRELOAD}"
                       DISCOVERY_TIMEOUT 60)
endif()
