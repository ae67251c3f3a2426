# granstudy::runner — concurrent sweeps of a study's jobs, resume, Slurm.
find_package(TBB REQUIRED)
find_package(Threads REQUIRED)
add_library(granstudy_runner writer.cpp signals.cpp runner.cpp job_run.cpp study_plan.cpp slurm_requeue.cpp sbatch_options.cpp
  slurm.cpp)
add_library(granstudy::runner ALIAS granstudy_runner)
target_include_directories(granstudy_runner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(granstudy_runner PUBLIC granstudy::engine granstudy::common granstudy::study granstudy::db TBB::tbb Threads::Threads
  PRIVATE granstudy::warnings)
