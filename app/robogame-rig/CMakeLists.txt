# The hardware-in-the-loop rig: emulated devices (emulators/) and the rig executable.
robogame_add_subfolders()
