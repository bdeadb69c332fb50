# End-to-end rig tests: robogame-rig and the unchanged robogame service against it, in real time
# (docs/rig.md). Label `rig`; each runs alone (RUN_SERIAL) because the service's timing is what they check.
if(EXISTS /usr/bin/python3)
  set(rig_python /usr/bin/python3)
else()
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  set(rig_python ${Python3_EXECUTABLE})
endif()

function(robogame_add_rig_test name script timeout)
  add_test(NAME ${name}
           COMMAND ${rig_python} ${CMAKE_CURRENT_SOURCE_DIR}/${script} --rig $<TARGET_FILE:robogame-rig>
                   --service $<TARGET_FILE:robogame> --work ${CMAKE_CURRENT_BINARY_DIR}/${name}
                   --preload "${ROBOGAME_PTY_PRELOAD}" --tool $<TARGET_FILE:robogame-tool> ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS rig TIMEOUT ${timeout} RUN_SERIAL TRUE)
endfunction()

robogame_add_rig_test(rig_devices rig_devices_test.py 120)
robogame_add_rig_test(rig_games rig_games_test.py 300)
robogame_add_rig_test(rig_faults rig_faults_test.py 240)
robogame_add_rig_test(rig_head rig_head_test.py 240)
