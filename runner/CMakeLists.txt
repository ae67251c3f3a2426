# granstudy::runner — studies, job identity, concurrent sweeps, resume.
find_package(TBB REQUIRED)
find_package(Threads REQUIRED)
add_library(granstudy_runner study.cpp identity.cpp writer.cpp signals.cpp runner.cpp shard.cpp process.cpp
  slurm.cpp)
add_library(granstudy::runner ALIAS granstudy_runner)
target_include_directories(granstudy_runner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(granstudy_runner PUBLIC granstudy::engine granstudy::common granstudy::db TBB::tbb Threads::Threads
  PRIVATE granstudy::warnings)
