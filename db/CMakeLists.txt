# granstudy::db — the SQLite results database: schema, migrations, transactions.
find_package(SQLite3 REQUIRED)
# The schema (a new database) and each migration (an older one), embedded.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/schema.sql GRANSTUDY_SCHEMA_SQL)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/migrations/2.sql GRANSTUDY_MIGRATION_2_SQL)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/migrations/3.sql GRANSTUDY_MIGRATION_3_SQL)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/migrations/4.sql GRANSTUDY_MIGRATION_4_SQL)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/migrations/5.sql GRANSTUDY_MIGRATION_5_SQL)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/migrations/6.sql GRANSTUDY_MIGRATION_6_SQL)
configure_file(schema_sql.hpp.in ${PROJECT_BINARY_DIR}/generated/db/schema_sql.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS schema.sql migrations/2.sql migrations/3.sql migrations/4.sql migrations/5.sql migrations/6.sql)

add_library(granstudy_db database.cpp statement.cpp read_only_query.cpp schema_check.cpp job_state.cpp study_life.cpp job_claims.cpp job_results.cpp
            job_queries.cpp merge.cpp host.cpp stored_values.cpp)
add_library(granstudy::db ALIAS granstudy_db)
target_include_directories(granstudy_db PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(granstudy_db PUBLIC granstudy::engine granstudy::common SQLite::SQLite3 PRIVATE granstudy::warnings)
target_compile_definitions(granstudy_db PRIVATE
  GRANSTUDY_VERSION="${PROJECT_VERSION}" GRANSTUDY_GIT_REV="${GRANSTUDY_GIT_REV}"
  GRANSTUDY_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
