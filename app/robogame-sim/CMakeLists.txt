# robogame-sim: the simulated world, the player models and the paper's experiments (docs/simulator.md).
# Its libraries are subfolders (added here like every module folder); the executable is below.
robogame_add_subfolders()
