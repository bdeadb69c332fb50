robogame_add_bench(bench_scip SOURCES bench_scip.cpp LIBS robogame_scip)
