# Fuzz targets (LLVMFuzzerTestOneInput) for the inputs granstudy reads from
# users: study files, LAMMPS data files, checkpoints, results databases. In every build each
# target is linked with replay_main.cpp and run by CTest over its corpus
# (seed inputs and every input that once crashed it: regression tests). With
# -DGRANSTUDY_FUZZ=ON and clang (scripts/fuzz.sh) they are libFuzzer binaries.
set(FUZZ_TARGETS study lammps_data lammps_dump checkpoint)
foreach(t IN LISTS FUZZ_TARGETS)
  add_executable(granstudy_replay_${t} fuzz_${t}.cpp replay_main.cpp)
  target_link_libraries(granstudy_replay_${t} PRIVATE granstudy::engine granstudy::study granstudy::warnings)
  add_test(NAME fuzz.replay_${t} COMMAND granstudy_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  if(GRANSTUDY_FUZZ)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_link_libraries(fuzz_${t} PRIVATE granstudy::engine granstudy::study)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()

find_package(SQLite3 REQUIRED)
# A results database from elsewhere: edits to a copy of a committed results
# file, then the report written from it (db/stored_values.hpp, report/data.cpp).
add_executable(granstudy_replay_results fuzz_results.cpp replay_main.cpp)
target_link_libraries(granstudy_replay_results PRIVATE granstudy::report SQLite::SQLite3 granstudy::warnings)
target_compile_definitions(granstudy_replay_results PRIVATE
  GRANSTUDY_FUZZ_RESULTS_TEMPLATE="${PROJECT_SOURCE_DIR}/studies/results/fig2.db")
add_test(NAME fuzz.replay_results COMMAND granstudy_replay_results ${CMAKE_CURRENT_SOURCE_DIR}/corpus/results)
if(GRANSTUDY_FUZZ)
  add_executable(fuzz_results fuzz_results.cpp)
  target_link_libraries(fuzz_results PRIVATE granstudy::report SQLite::SQLite3)
  target_compile_definitions(fuzz_results PRIVATE
    GRANSTUDY_FUZZ_RESULTS_TEMPLATE="${PROJECT_SOURCE_DIR}/studies/results/fig2.db")
  target_link_options(fuzz_results PRIVATE -fsanitize=fuzzer)
endif()
