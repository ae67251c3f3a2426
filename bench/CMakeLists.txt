# granstudy-bench: performance against LAMMPS; run on purpose, never from ctest.
find_package(Boost 1.74 REQUIRED)
add_executable(granstudy-bench bench.cpp lammps_run.cpp dense.cpp progress_ab.cpp)
target_link_libraries(granstudy-bench PRIVATE granstudy::engine granstudy::common granstudy::cli_args granstudy::runner granstudy::study
  granstudy::db Boost::headers granstudy::warnings)
