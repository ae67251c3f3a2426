# granstudy::report — `granstudy report`: the paper's claims judged from the databases.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(granstudy_report data.cpp stats.cpp analysis.cpp claims.cpp plots.cpp svg.cpp report.cpp)
add_library(granstudy::report ALIAS granstudy_report)
target_include_directories(granstudy_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(granstudy_report PUBLIC granstudy::engine granstudy::common granstudy::db granstudy::figures
  Eigen3::Eigen PRIVATE granstudy::warnings)
