# A stand-in for the real link graph, to show the layer check catches a wrong
# link: configured by tests/CMakeLists.txt once as built (must pass) and once
# with figures linking the runner through another layer (must fail).
cmake_minimum_required(VERSION 3.25)
project(granstudy_layers_check NONE)
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/layers.cmake)
foreach(t engine common study db figures runner)
  add_library(granstudy_${t} INTERFACE)
endforeach()
add_library(TBB::tbb INTERFACE IMPORTED)
add_library(granstudy::study ALIAS granstudy_study)
target_link_libraries(granstudy_study INTERFACE granstudy_engine granstudy_common)
target_link_libraries(granstudy_db INTERFACE granstudy_engine granstudy_common)
target_link_libraries(granstudy_figures INTERFACE granstudy::study granstudy_db)
target_link_libraries(granstudy_runner INTERFACE granstudy::study granstudy_db TBB::tbb)
if(WRONG STREQUAL "runner_in_db")
  # figures -> db -> runner -> TBB: two rules broken, one link.
  target_link_libraries(granstudy_db INTERFACE $<LINK_ONLY:granstudy_runner>)
endif()
granstudy_check_layers()
