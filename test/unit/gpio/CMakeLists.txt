robogame_add_test(gpio_test SOURCES cup_switch_test.cpp
                  LIBS robogame_gpio robogame_emu_cup robogame_alloc_counter)
