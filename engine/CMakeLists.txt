# granstudy::engine — one simulation, single-threaded and reentrant.
add_library(granstudy_engine
  params.cpp
  scene.cpp
  neighbor.cpp
  force.cpp
  integrate.cpp
  simulation.cpp
  checkpoint.cpp
  measure.cpp
  output.cpp)
add_library(granstudy::engine ALIAS granstudy_engine)
target_include_directories(granstudy_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(granstudy_engine
  PUBLIC nlohmann_json::nlohmann_json granstudy::options
  PRIVATE granstudy::warnings)
