# granstudy::figures — figure queries, fits (Eigen) and gnuplot plots.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Boost.Math (header-only): the t quantile of the accuracy figure's intervals, as report/ reads them.
find_package(Boost 1.74 REQUIRED)
set(GRANSTUDY_QUERY_ENTRIES "")
file(GLOB query_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/db/queries/*.sql)
list(SORT query_files)
foreach(q ${query_files})
  get_filename_component(qname ${q} NAME_WE)
  file(READ ${q} qsql)
  string(APPEND GRANSTUDY_QUERY_ENTRIES "  {\"${qname}\", R\"granstudy_sql(${qsql})granstudy_sql\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${q})
endforeach()
configure_file(queries_sql.hpp.in ${PROJECT_BINARY_DIR}/generated/figures/queries_sql.hpp @ONLY)

add_library(granstudy_figures figures.cpp plot.cpp packing.cpp hard_sphere.cpp pile.cpp accuracy.cpp fit.cpp
  user_plots.cpp)
add_library(granstudy::figures ALIAS granstudy_figures)
target_include_directories(granstudy_figures PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(granstudy_figures PUBLIC granstudy::engine granstudy::common granstudy::study granstudy::db Eigen3::Eigen
  PRIVATE Boost::headers granstudy::warnings)
