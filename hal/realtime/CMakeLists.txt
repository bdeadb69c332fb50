# Scheduling and memory locking of one thread (the loop's) and the process.
add_library(robogame_hal_realtime STATIC realtime.cpp)
target_link_libraries(robogame_hal_realtime PRIVATE robogame_warnings)
