robogame_add_bench(bench_devices SOURCES bench_devices.cpp
                   LIBS robogame_service robogame_emu_drives robogame_emu_cup)
