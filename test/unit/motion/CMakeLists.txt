robogame_add_test(motion_test SOURCES kinematics_test.cpp envelope_test.cpp roam_test.cpp blind_memory_test.cpp
                  person_memory_test.cpp stall_test.cpp
                  LIBS robogame_motion
                  robogame_alloc_counter)
