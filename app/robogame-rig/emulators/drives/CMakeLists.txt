# Three emulated CiA 402 drives on the rig's CAN transport (unix SEQPACKET), with fault knobs.
add_library(robogame_emu_drives STATIC emulated_drive.cpp emulated_drive_bus.cpp)
target_link_libraries(robogame_emu_drives PUBLIC robogame_can robogame_cia402 robogame_core
                      PRIVATE robogame_warnings)
