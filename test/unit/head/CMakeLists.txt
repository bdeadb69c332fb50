# The head: the HT16K33 layout, the adapter against the emulated chip, and a scripted game whose
# expressions are read back from the chip's registers.
robogame_add_test(head_test SOURCES ht16k33_test.cpp head_game_test.cpp
                  LIBS robogame_head robogame_emu_head robogame_service robogame_face_file robogame_alloc_counter)
