# The option reader of every executable (granstudy, granstudy-bench): a small
# library of its own, so that the benchmark parses as the CLI does.
add_library(granstudy_cli_args args.cpp)
add_library(granstudy::cli_args ALIAS granstudy_cli_args)
target_include_directories(granstudy_cli_args PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(granstudy_cli_args PUBLIC granstudy::engine PRIVATE granstudy::common granstudy::warnings)

# The sweep's progress board (`granstudy run`): a library of its own, so that
# the tests read what it prints.
add_library(granstudy_cli_board sweep_board.cpp)
add_library(granstudy::cli_board ALIAS granstudy_cli_board)
target_include_directories(granstudy_cli_board PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(granstudy_cli_board PUBLIC granstudy::runner PRIVATE granstudy::common granstudy::warnings)

# The granstudy executable: a thin driver over the libraries; its commands are commands.cpp's list.
add_executable(granstudy main.cpp commands.cpp progress.cpp simulate.cpp study_commands.cpp
  figure_command.cpp slurm_commands.cpp)
target_link_libraries(granstudy PRIVATE granstudy::cli_args granstudy::cli_board granstudy::engine granstudy::common granstudy::db
  granstudy::study granstudy::runner granstudy::figures granstudy::report granstudy::warnings)
target_compile_definitions(granstudy PRIVATE
  GRANSTUDY_VERSION="${PROJECT_VERSION}" GRANSTUDY_GIT_REV="${GRANSTUDY_GIT_REV}")
