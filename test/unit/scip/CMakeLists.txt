robogame_add_test(scip_test SOURCES scip_test.cpp decoder_test.cpp LIBS robogame_scip robogame_alloc_counter)

# robogame-tool scip-decode on committed captures (the fuzz seed corpus).
if(ROBOGAME_BUILD_TESTS)
  set(corpus ${PROJECT_SOURCE_DIR}/test/fuzz/scip/corpus)
  add_test(NAME scip_decode_tool_scan COMMAND robogame-tool scip-decode ${corpus}/garbage.txt)
  set_tests_properties(scip_decode_tool_scan PROPERTIES LABELS unit
                       PASS_REGULAR_EXPRESSION "\"timestamp\":5,\"first_step\":44,\"last_step\":725,\"cluster\":1,\"remaining\":0,\"ranges\":\\[1000,1000")
  add_test(NAME scip_decode_tool_bad_checksum COMMAND robogame-tool scip-decode ${corpus}/bad_checksum.txt)
  set_tests_properties(scip_decode_tool_bad_checksum PROPERTIES LABELS unit
                       PASS_REGULAR_EXPRESSION "\"error\":\"bad_data_checksum\",\"error_line\":3")
  add_test(NAME scip_decode_tool_info COMMAND robogame-tool scip-decode ${corpus}/vv.txt)
  set_tests_properties(scip_decode_tool_info PROPERTIES LABELS unit
                       PASS_REGULAR_EXPRESSION "\"SERI\":\"H0614967\"}}")
endif()
