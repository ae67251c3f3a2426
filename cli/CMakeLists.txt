# The granstudy executable: a thin driver over the libraries.
add_executable(granstudy main.cpp args.cpp progress.cpp simulate.cpp)
target_link_libraries(granstudy PRIVATE granstudy::engine granstudy::warnings)
target_compile_definitions(granstudy PRIVATE
  GRANSTUDY_VERSION="${PROJECT_VERSION}" GRANSTUDY_GIT_REV="${GRANSTUDY_GIT_REV}")
