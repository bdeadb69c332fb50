robogame_add_test(service_test SOURCES service_loop_test.cpp tick_stats_test.cpp control_test.cpp
                  LIBS robogame_service robogame_logging robogame_alloc_counter)

# The service and the simulator as processes against the hardening cases (docs/reliability.md).
robogame_add_test(service_hardening_test SOURCES hardening_test.cpp LABELS host)
if(TARGET service_hardening_test)
  target_compile_definitions(service_hardening_test PRIVATE ROBOGAME_BIN="$<TARGET_FILE:robogame>"
                             ROBOGAME_SIM_BIN="$<TARGET_FILE:robogame-sim>")
  add_dependencies(service_hardening_test robogame robogame-sim)
endif()
