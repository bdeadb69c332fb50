robogame_add_test(core_test
  SOURCES vec2_pose_test.cpp angles_test.cpp time_test.cpp fixed_vector_test.cpp ring_buffer_test.cpp
          switch_monitor_test.cpp
  LIBS robogame_core robogame_switch_monitor)
