# granstudy::common — what every layer shares, the engine included: atomic output
# files, checked input files, strictly read JSON, the nearest name of a typo. Depends on the C++ standard
# library and nlohmann-json only.
add_library(granstudy_common files.cpp json_input.cpp csv.cpp process.cpp names.cpp)
add_library(granstudy::common ALIAS granstudy_common)
target_include_directories(granstudy_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(granstudy_common PUBLIC nlohmann_json::nlohmann_json PRIVATE granstudy::warnings)
