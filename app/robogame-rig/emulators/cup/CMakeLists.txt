# The emulated cup switch: gpioevent_data records with bounce into a pipe or FIFO, with fault knobs.
add_library(robogame_emu_cup STATIC emulated_cup.cpp)
target_link_libraries(robogame_emu_cup PUBLIC robogame_core PRIVATE robogame_warnings)
