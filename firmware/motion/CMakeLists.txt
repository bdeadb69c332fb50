add_library(robogame_motion STATIC kinematics.cpp envelope.cpp limits.cpp roam.cpp blind_memory.cpp person_memory.cpp
            wheel_odometry.cpp stall.cpp)
target_link_libraries(robogame_motion PUBLIC robogame_core PRIVATE robogame_warnings)
