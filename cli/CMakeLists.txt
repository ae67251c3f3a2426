# The granstudy executable: a thin driver over the libraries.
add_executable(granstudy main.cpp args.cpp progress.cpp sweep_board.cpp simulate.cpp study_commands.cpp figure_command.cpp slurm_commands.cpp)
target_link_libraries(granstudy PRIVATE granstudy::engine granstudy::common granstudy::db granstudy::study granstudy::runner granstudy::figures granstudy::warnings)
target_compile_definitions(granstudy PRIVATE
  GRANSTUDY_VERSION="${PROJECT_VERSION}" GRANSTUDY_GIT_REV="${GRANSTUDY_GIT_REV}")
