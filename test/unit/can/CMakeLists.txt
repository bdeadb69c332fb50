# Label host: these tests join helper threads, which hung under qemu-user here (CanTransport.MirrorsBothDirections-
# ToACandumpLog timed out at 600 s), so the cross test presets leave them to the native dev run.
robogame_add_test(can_test SOURCES can_transport_test.cpp LIBS robogame_can robogame_alloc_counter LABELS host)
