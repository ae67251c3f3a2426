// Fuzz target: a results database from elsewhere. The input is a list of
// edits (16 bytes each) made to a copy of a committed results file
// (studies/results/fig2.db): a value of a result, a distribution, a job's
// parameters or state, a study's name set to NULL, a number, a special real,
// text, nested JSON or a parameter of another type, or the row deleted. Then
// `granstudy report` is written from it. A clear refusal (a runtime_error:
// DbError, DataError) is the only acceptable failure; a crash, a hang or any
// other exception is a bug.
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>

#include "report/report.hpp"

namespace {

namespace fs = std::filesystem;

struct Column {
  const char* table;
  const char* column;
};
constexpr Column kColumns[] = {
    {"results", "coordination_number"}, {"results", "phi_final"},     {"results", "surface_height"},
    {"results", "sliding_fraction"},    {"results", "box_x"},         {"results", "box_y"},
    {"results", "n_mobile"},            {"results", "n_bulk"},        {"distributions", "value"},
    {"distributions", "lo"},            {"distributions", "hi"},      {"distributions", "bin"},
    {"distributions", "kind"},          {"jobs", "params_json"},      {"jobs", "state"},
    {"jobs", "job_id"},                 {"studies", "name"},          {"study_jobs", "job_id"}};
constexpr const char* kParamKeys[] = {"mu", "eps", "kn", "seed", "N", "phi_i", "contact", "bulk_bottom", "Lx", "nokey"};

const std::string& template_bytes() {
  static const std::string bytes = [] {
    std::ifstream in(GRANSTUDY_FUZZ_RESULTS_TEMPLATE, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }();
  return bytes;
}

void bind_value(sqlite3_stmt* st, int index, std::uint8_t kind, const std::uint8_t* payload) {
  double real = 0;
  std::int64_t integer = 0;
  std::memcpy(&real, payload, 8);
  std::memcpy(&integer, payload, 8);
  const double specials[] = {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                             1e308, -0.0, 13, -1, 0.5, 1, 0, 1e-300, 12, 6};
  switch (kind % 8) {
    case 0: sqlite3_bind_null(st, index); break;
    case 1: sqlite3_bind_int64(st, index, integer); break;
    case 2: sqlite3_bind_double(st, index, real); break;
    case 3: sqlite3_bind_text(st, index, reinterpret_cast<const char*>(payload), 11, SQLITE_TRANSIENT); break;
    case 4: sqlite3_bind_double(st, index, specials[payload[0] % std::size(specials)]); break;
    case 5: {
      const std::size_t depth = static_cast<std::size_t>(payload[0]) * 4 + payload[1];
      const std::string nested = std::string(depth, '[') + std::string(depth, ']');
      sqlite3_bind_text(st, index, nested.c_str(), static_cast<int>(nested.size()), SQLITE_TRANSIENT);
      break;
    }
    default: {
      const char* values[] = {"null", "\"x\"", "[1]", "{}", "1e999", "-1", "true", "0", "1e308", "\"hertz\""};
      const std::string v = values[payload[0] % std::size(values)];
      sqlite3_bind_text(st, index, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    }
  }
}

// One edit: b0 the column, b1..2 the row (modulo the table's rows), b3 what,
// b4.. the value's bytes.
void apply(sqlite3* db, const std::uint8_t* e) {
  const Column& c = kColumns[e[0] % std::size(kColumns)];
  const std::string rows = std::string("(SELECT rowid FROM ") + c.table + " ORDER BY rowid LIMIT 1 OFFSET (?1 % max(1, " +
                           "(SELECT count(*) FROM " + c.table + "))))";
  std::string sql;
  const std::uint8_t what = e[3];
  if (what % 16 == 15) {
    sql = std::string("DELETE FROM ") + c.table + " WHERE rowid = " + rows;
  } else if (std::string(c.column) == "params_json" && what % 16 >= 12) {
    // A parameter of another type: the JSON kept, one key's value replaced.
    sql = std::string("UPDATE jobs SET params_json = json_set(params_json, '$.") + kParamKeys[e[4] % std::size(kParamKeys)] +
          "', json(?2)) WHERE rowid = " + rows;
  } else {
    sql = std::string("UPDATE ") + c.table + " SET " + c.column + " = ?2 WHERE rowid = " + rows;
  }
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) != SQLITE_OK) return;
  sqlite3_bind_int(st, 1, e[1] | (e[2] << 8));
  if (sql.find("?2") != std::string::npos) bind_value(st, 2, what % 16 >= 12 ? 7 : what, e + 5);
  sqlite3_step(st);  // a constraint may refuse the edit: then the file is as it was
  sqlite3_finalize(st);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path dir = fs::temp_directory_path() / ("granstudy-fuzz-results-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "results.db").string();
  {
    std::ofstream out(path, std::ios::binary);
    out << template_bytes();
  }
  sqlite3* db = nullptr;
  if (sqlite3_open(path.c_str(), &db) == SQLITE_OK) {
    sqlite3_exec(db, "PRAGMA journal_mode = DELETE; BEGIN", nullptr, nullptr, nullptr);
    for (std::size_t k = 0; k + 16 <= size && k < 16 * 64; k += 16) apply(db, data + k);
    sqlite3_exec(db, "COMMIT", nullptr, nullptr, nullptr);
  }
  sqlite3_close(db);
  std::FILE* sink = std::fopen("/dev/null", "w");
  granstudy::report::ReportOptions opt;
  opt.db_paths = {path};
  opt.out_dir = (dir / "report").string();
  opt.out = sink;
  try {
    granstudy::report::write_report(opt);
  } catch (const std::runtime_error&) {
  }
  std::fclose(sink);
  fs::remove_all(dir);
  return 0;
}
