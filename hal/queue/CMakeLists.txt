# The one lock-free single-producer single-consumer queue (header only, over Boost.Lockfree).
add_library(robogame_queue INTERFACE)
target_link_libraries(robogame_queue INTERFACE Boost::headers Threads::Threads)
