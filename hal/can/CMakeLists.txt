# CAN transport: SocketCAN (AF_CAN raw) on the robot, AF_UNIX SOCK_SEQPACKET on the rig; candump-format log.
add_library(robogame_can STATIC can_transport.cpp candump_log.cpp error_frame.cpp)
target_link_libraries(robogame_can PUBLIC robogame_cia402 robogame_core robogame_queue Threads::Threads
                      PRIVATE robogame_warnings)
