# Label host: starts the CAN log's writer thread (see test/unit/can): native dev run only.
robogame_add_test(robot_devices_test SOURCES robot_devices_test.cpp
                  LIBS robogame_service robogame_emu_drives robogame_emu_cup robogame_logging LABELS host)
