robogame_add_test(systemd_test SOURCES service_notifier_test.cpp LIBS robogame_hal_systemd robogame_service)

# The unit file: `systemd-analyze verify` clean, offline security exposure at most 2.5.
add_test(NAME systemd_unit_check
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_unit.sh ${PROJECT_SOURCE_DIR}/config/robogame.service
                 $<TARGET_FILE:robogame>)
set_tests_properties(systemd_unit_check PROPERTIES LABELS "unit;host")
