# granstudy::engine — one simulation, single-threaded and reentrant.
add_library(granstudy_engine
  params.cpp
  restitution.cpp
  scene.cpp
  lammps_io.cpp
  neighbor.cpp
  displacement.cpp
  force.cpp
  contact_kernels.cpp
  simd.cpp
  integrate.cpp
  simulation.cpp
  stall.cpp
  checkpoint.cpp
  measure.cpp
  collision.cpp)
add_library(granstudy::engine ALIAS granstudy_engine)
target_include_directories(granstudy_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(granstudy_engine
  PUBLIC nlohmann_json::nlohmann_json granstudy::options
  PRIVATE granstudy::common granstudy::warnings)

# The force-law kernels (contact_kernels.cpp) are one SIMD loop each, compiled
# for SSE2, AVX2 and AVX-512 in one portable binary (function target
# attributes, chosen at run time: simd.cpp). -fopenmp-simd enables only
# `#pragma omp simd` (no OpenMP runtime, no threads). -fno-trapping-math lets
# GCC if-convert the Coulomb selection: it only assumes that no floating-point
# operation traps (none does: exceptions are masked), and changes no value;
# the bit-identity of every path with the scalar reference is tested
# (tests/test_simd_paths.cpp).
set_source_files_properties(contact_kernels.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")

# Under ThreadSanitizer (scripts/sanitize.sh thread) the engine itself is not
# instrumented: it is single-threaded by design and ~30x slower under TSan,
# which would put the sweeps of the runner tests past their time limits. The
# runner, its writer thread and the database layer, where the threads meet,
# stay instrumented; the engine's reentrancy is tested bit for bit
# (tests/test_threads.cpp).
if(GRANSTUDY_SANITIZE STREQUAL "thread")
  target_compile_options(granstudy_engine PRIVATE -fno-sanitize=thread)
endif()
