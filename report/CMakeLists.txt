# granstudy::report — `granstudy report`: the paper's claims judged from the databases.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Boost.Math (header-only, Debian libboost-math-dev): the distributions of report/stats.cpp.
find_package(Boost 1.74 REQUIRED)
add_library(granstudy_report data.cpp stats.cpp analysis.cpp judging_policy.cpp judges_packing.cpp judges_hard_sphere.cpp
            judges_preparation.cpp claims.cpp accuracy.cpp plots.cpp svg.cpp report.cpp)
add_library(granstudy::report ALIAS granstudy_report)
target_include_directories(granstudy_report PUBLIC ${PROJECT_SOURCE_DIR})
# The source tree, whose code folders `report --out` may not write into.
target_compile_definitions(granstudy_report PRIVATE GRANSTUDY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(granstudy_report PUBLIC granstudy::engine granstudy::common granstudy::db granstudy::figures
  Eigen3::Eigen PRIVATE Boost::headers granstudy::warnings)
