# granstudy::common — what every layer above the engine shares: atomic output
# files, checked input files, strictly read JSON. Depends on the C++ standard
# library and nlohmann-json only.
add_library(granstudy_common files.cpp json_input.cpp csv.cpp process.cpp)
add_library(granstudy::common ALIAS granstudy_common)
target_include_directories(granstudy_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(granstudy_common PUBLIC nlohmann_json::nlohmann_json PRIVATE granstudy::warnings)
