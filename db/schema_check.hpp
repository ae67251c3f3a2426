// A database is checked against the schema granstudy writes before any of its
// statements run: a table, index, view or trigger granstudy did not create
// (a trigger planted to run on `forget`'s DELETE, a view that reads other
// rows) refuses the file with the object's name. Tables and indexes are known
// by name (db/schema.sql and every migration's); the one view by its text as
// a schema wrote it; granstudy writes no trigger.
#pragma once

#include <string>

struct sqlite3;

namespace granstudy::db {

// Throws DbError "<path>: trigger 'x' is not one granstudy writes: …".
void check_schema_objects(sqlite3* db, const std::string& path);

}  // namespace granstudy::db
