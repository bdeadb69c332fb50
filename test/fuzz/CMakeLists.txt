robogame_add_subfolders()
