robogame_add_test(service_test SOURCES service_loop_test.cpp tick_stats_test.cpp control_test.cpp
                  LIBS robogame_service robogame_logging robogame_alloc_counter)
