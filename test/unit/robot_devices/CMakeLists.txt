robogame_add_test(robot_devices_test SOURCES robot_devices_test.cpp
                  LIBS robogame_service robogame_emu_drives robogame_emu_cup robogame_logging)
