# One folder per emulated device; each is a library that tests and the rig link.
robogame_add_subfolders()
