# CANopen (CiA 301) frame codecs and the CiA 402 drive state machine: pure code, no I/O.
add_library(robogame_cia402 STATIC cia301.cpp cia402.cpp)
target_link_libraries(robogame_cia402 PUBLIC robogame_core PRIVATE robogame_warnings)
