# Label host: the loop's tests start the async logging thread and the control socket's thread; joining them
# hung under qemu-user here (ServiceLoop.TicksAllocateNothingAfterStartUp timed out at 600 s), so the cross
# test presets leave them to the native dev run.
robogame_add_test(service_test SOURCES service_loop_test.cpp tick_stats_test.cpp control_test.cpp
                  LIBS robogame_service robogame_logging robogame_alloc_counter LABELS host)
