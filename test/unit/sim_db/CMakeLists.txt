# robogame-sim play --db, run twice on one file, checked with robogame-tool db export. Label host: it execs
# host binaries (native run only).
robogame_add_test(sim_db_test SOURCES sim_db_test.cpp LIBS robogame_store LABELS host)
if(TARGET sim_db_test)
  target_compile_definitions(sim_db_test PRIVATE ROBOGAME_SIM="$<TARGET_FILE:robogame-sim>"
                                                 ROBOGAME_TOOL="$<TARGET_FILE:robogame-tool>")
  add_dependencies(sim_db_test robogame-sim robogame-tool)
endif()
