robogame_add_test(drive_test SOURCES drive_bus_test.cpp emulated_drive_test.cpp wheel_odometry_test.cpp
                  LIBS robogame_drive robogame_emu_drives robogame_alloc_counter)
robogame_add_test(drive_rig_test SOURCES end_to_end_test.cpp LIBS robogame_drive robogame_emu_drives
                  LABELS rig)
