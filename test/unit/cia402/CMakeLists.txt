robogame_add_test(cia402_test SOURCES wire_test.cpp state_machine_test.cpp LIBS robogame_cia402)
