# The head's LED matrix: an HT16K33 over Linux i2c-dev (or the rig's emulated chip on a unix socket).
add_library(robogame_head STATIC head_display.cpp ht16k33.cpp)
target_link_libraries(robogame_head PUBLIC robogame_face robogame_core PRIVATE robogame_warnings)
