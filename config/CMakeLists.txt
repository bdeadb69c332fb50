# Files the Debian package installs besides the binaries: configuration, systemd unit, user, udev, network.
include(GNUInstallDirs)
install(FILES robogame.toml DESTINATION /etc/robogame COMPONENT robogame)
# The face file, to edit and name in [head] frames (the programs have the same file built in).
install(FILES face.txt DESTINATION /etc/robogame COMPONENT robogame)
install(FILES leg_model.txt DESTINATION /etc/robogame COMPONENT robogame)
install(FILES robogame.service DESTINATION /lib/systemd/system COMPONENT robogame)
install(FILES robogame.sysusers DESTINATION /usr/lib/sysusers.d RENAME robogame.conf COMPONENT robogame)
install(FILES 99-robogame.rules DESTINATION /lib/udev/rules.d COMPONENT robogame)
install(FILES 80-robogame-can0.network DESTINATION /lib/systemd/network COMPONENT robogame)
