robogame_add_test(service_test SOURCES service_loop_test.cpp tick_stats_test.cpp control_test.cpp
                  LIBS robogame_service robogame_logging robogame_alloc_counter)

# The service and the simulator as processes against the hardening cases (docs/reliability.md).
robogame_add_test(service_hardening_test SOURCES hardening_test.cpp LIBS robogame_child_process LABELS host)
if(TARGET service_hardening_test)
  target_compile_definitions(service_hardening_test PRIVATE ROBOGAME_BIN="$<TARGET_FILE:robogame>"
                             ROBOGAME_SIM_BIN="$<TARGET_FILE:robogame-sim>")
  add_dependencies(service_hardening_test robogame robogame-sim)
endif()

# Item 4 of issue 16: only the loop's thread is SCHED_FIFO in a running service, the helpers SCHED_OTHER.
set(thread_policy_flags)
if(ROBOGAME_SANITIZE)
  set(thread_policy_flags --sanitized)  # the sanitizer runtime makes mlockall a no-op
endif()
add_test(NAME service_thread_policy
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/thread_policy_test.py $<TARGET_FILE:robogame>
                 ${CMAKE_CURRENT_BINARY_DIR}/thread_policy ${thread_policy_flags})
set_tests_properties(service_thread_policy PROPERTIES LABELS "unit;host" SKIP_RETURN_CODE 77 TIMEOUT 90)
