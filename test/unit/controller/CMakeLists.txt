robogame_add_test(controller_test SOURCES controller_test.cpp odometry_history_test.cpp
                  LIBS robogame_controller robogame_alloc_counter)
