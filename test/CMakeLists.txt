# unit/: one folder per module under test; bench/: Google Benchmark binaries; fuzz/: libFuzzer targets;
# rig/: end-to-end tests against emulated devices.
robogame_add_subfolders()
