# Test helpers shared by several test binaries.
add_library(robogame_alloc_counter STATIC alloc_counter.cpp)
target_link_libraries(robogame_alloc_counter PRIVATE robogame_warnings)

# The store tests' fault and power-cut VFS (wraps hal/store's counting VFS).
add_library(robogame_fault_vfs STATIC fault_vfs.cpp)
target_link_libraries(robogame_fault_vfs PUBLIC robogame_store PRIVATE robogame_warnings)

robogame_add_test(alloc_counter_test SOURCES alloc_counter_test.cpp LIBS robogame_alloc_counter)

# A program run as a child process with its output read by the test (the service and tool tests).
add_library(robogame_child_process STATIC child_process.cpp)
target_link_libraries(robogame_child_process PRIVATE robogame_warnings)
