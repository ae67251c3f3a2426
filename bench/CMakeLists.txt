# granstudy-bench: performance against LAMMPS; run on purpose, never from ctest.
add_executable(granstudy-bench bench.cpp lammps_run.cpp dense.cpp)
target_link_libraries(granstudy-bench PRIVATE granstudy::engine granstudy::common granstudy::cli_args granstudy::warnings)
