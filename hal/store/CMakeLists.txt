# Persistence of players, case bases, games, PSI history and paths in SQLite (WAL, synchronous=FULL).
find_package(SQLite3 REQUIRED)
find_package(spdlog REQUIRED)

add_library(robogame_store STATIC
  crc32c.cpp
  path_codec.cpp
  io_vfs.cpp
  database.cpp
  database_schema.cpp
  database_writes.cpp
  database_case_log.cpp
  database_check.cpp
  database_reads.cpp
  store.cpp)
target_link_libraries(robogame_store PUBLIC SQLite::SQLite3 spdlog::spdlog robogame_queue Threads::Threads
                      PRIVATE robogame_warnings)
