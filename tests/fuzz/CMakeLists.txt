# Fuzz targets (LLVMFuzzerTestOneInput) for the inputs granstudy reads from
# users: study files, LAMMPS data files, checkpoints. In every build each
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
