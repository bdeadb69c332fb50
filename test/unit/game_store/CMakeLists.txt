# Label host: the store's writer thread is joined (native run only, as test/unit/store).
robogame_add_test(game_store_test SOURCES game_recorder_test.cpp
                  LIBS robogame_game_store robogame_service robogame_alloc_counter LABELS host)
