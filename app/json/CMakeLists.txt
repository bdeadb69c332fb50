# JSON text with nlohmann-json: the one serialisation policy (json_text.hpp) and the documents built from
# protocol types. Used by app/ only; firmware/ does not depend on it.
add_library(robogame_json STATIC scip_reply_json.cpp)
target_link_libraries(robogame_json PUBLIC nlohmann_json::nlohmann_json robogame_scip PRIVATE robogame_warnings)
