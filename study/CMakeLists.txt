# granstudy::study — study files, their expansion into jobs, job identity and
# shards. Pure: no threads, no database, no files written. Depends on the
# engine (SimParams) and common/ only.
add_library(granstudy_study study.cpp identity.cpp shard.cpp)
add_library(granstudy::study ALIAS granstudy_study)
target_include_directories(granstudy_study PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(granstudy_study PUBLIC granstudy::engine granstudy::common PRIVATE granstudy::warnings)
