# robogame-sim record: labelled laser recordings of scripted rooms with people (docs/perception.md,
# "Synthetic recordings").
add_library(robogame_sim_recorder STATIC scenario.cpp recording.cpp)
target_link_libraries(robogame_sim_recorder PUBLIC robogame_sim_world robogame_core PRIVATE robogame_warnings)
