# The emulated HT16K33 of the head: the chip's registers behind a unix SOCK_SEQPACKET socket.
add_library(robogame_emu_head STATIC emulated_head.cpp)
target_link_libraries(robogame_emu_head PUBLIC robogame_head robogame_face robogame_core PRIVATE robogame_warnings)
