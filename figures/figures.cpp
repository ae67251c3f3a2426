// `granstudy figure`: the registry of the paper's figures (one row each:
// name, the study it is drawn from, any other study it needs, the function
// that draws it), which jobs a figure still misses, and the two entry points.
// A figure's query is db/queries/NAME.sql; its drawing lives with its family
// (packing.cpp, hard_sphere.cpp, pile.cpp, accuracy.cpp; shared tools in plot.*).
#include "common/json_input.hpp"
#include "common/text.hpp"
#include "figures/figures.hpp"

#include "db/stored_values.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>

#include "db/store.hpp"
#include "figures/plot.hpp"
#include "figures/queries_sql.hpp"
#include "study/study.hpp"

namespace granstudy::figures {

namespace {

struct Figure {
  std::string_view name;
  std::string_view study;  // the study it is drawn from unless --study says otherwise
  std::string_view second_study;   // another study whose jobs it needs too ("" for none)
  bool (*draw)(Context&);
  bool beside = false;  // draws a --beside study lighter beside its own
};

// Adding a figure: one row here, its query in db/queries/, its function in its family's file.
constexpr Figure kFigures[] = {
    {"fig1", "fig2", "", fig1},
    {"fig2", "fig2", "", fig2, true},
    {"fig3", "fig2", "", fig3, true},
    {"fig4", "fig2", "", fig4, true},
    {"fig5", "fig2", "", fig5, true},
    {"fig6", "fig2", "fig7_tall", fig6},  // the near-contact g of both studies' k_n
    {"fig7", "fig7_tall", "fig7b_tall", fig7},  // the paper's pile height, both panels (a 17 d pile: --study fig7)
    {"fig8", "fig2", "", fig8, true},
    {"fig9", "fig9", "", fig9, true},
    {"accuracy", "accuracy", "", accuracy},
};

const Figure& find_figure(const std::string& name) {
  for (const auto& f : kFigures)
    if (f.name == name) return f;
  throw std::invalid_argument("unknown figure '" + name + "' (fig1 ... fig9, accuracy, all)");
}

// --study and --beside take a study or a comma list of them (a figure's points from the
// union of their jobs: figure 9's seeds 1-2 in fig9_tall, 3-4 in rev2_fig7_fig9); the
// queries test membership in the list (db/queries/*.sql). Names hold no comma (study/study.cpp).
std::vector<std::string> split_studies(const std::string& list, const char* option) {
  std::vector<std::string> out;
  std::size_t from = 0;
  while (true) {
    const std::size_t comma = list.find(',', from);
    const std::string name = list.substr(from, comma == std::string::npos ? std::string::npos : comma - from);
    if (name.empty()) throw std::invalid_argument(std::string(option) + " " + list + ": an empty study name in the list");
    out.push_back(name);
    if (comma == std::string::npos) return out;
    from = comma + 1;
  }
}

// A figure's own studies, or only those that --study names.
std::vector<std::string> studies_needed(const Figure& f, const FigureOptions& opt) {
  if (!opt.study.empty()) return split_studies(opt.study, "--study");
  std::vector<std::string> out{std::string(f.study)};
  if (!f.second_study.empty()) out.emplace_back(f.second_study);
  return out;
}

// The queries' :study is the figure's study, or the whole --study list; :second_study the
// figure's second one (figures 6 and 7 without --study).
Context context(db::Database& d, const Figure& f, const FigureOptions& opt) {
  const std::vector<std::string> studies = studies_needed(f, opt);
  if (!opt.study.empty())
    return Context{d, opt, fs::path(opt.out_dir), opt.study, std::string(), f.beside ? opt.beside : std::string()};
  return Context{d, opt, fs::path(opt.out_dir), studies.front(), studies.size() > 1 ? studies[1] : std::string(),
                 f.beside ? opt.beside : std::string()};
}

// --beside names a study: its file in --studies or its name in the database.
void require_beside(db::Database& d, const FigureOptions& opt) {
  if (opt.beside.empty()) return;
  for (const std::string& name : split_studies(opt.beside, "--beside")) {
    if (fs::exists(fs::path(opt.studies_dir) / (name + ".json"))) continue;
    db::Stmt st = d.prepare("SELECT 1 FROM studies WHERE name = ?1");
    st.bind(1, name);
    if (!st.step())
      throw std::invalid_argument("--beside " + opt.beside + ": no study file " +
                                  (fs::path(opt.studies_dir) / (name + ".json")).string() +
                                  " and the database holds no study " + name);
  }
}

// ------------------------------------------------------------ missing jobs

struct Completeness {
  std::size_t total = 0, done = 0;
  std::size_t stalled = 0;  // ended without reaching ke_stop: left out of the figure
  std::vector<std::string> studies_missing;  // "fig7 (12 of 20 not done)"
};

Completeness completeness(db::Database& d, const FigureOptions& opt, const std::vector<std::string>& studies) {
  Completeness c;
  for (const auto& name : studies) {
    const fs::path file = fs::path(opt.studies_dir) / (name + ".json");
    // The study file in --studies, or else the study as the database stored it
    // at its last run (a study is named the same way everywhere).
    std::optional<study::Study> found;
    if (fs::exists(file)) {
      found = study::load_study(file.string());
    } else {
      db::Stmt spec = d.prepare("SELECT spec_json FROM studies WHERE name = ?1");
      spec.bind(1, name);
      if (spec.step())
        found = study::parse_study(common::parse_json_input(spec.text(0)), "the database's study " + name, ".");
    }
    if (!found) {
      c.studies_missing.push_back(name + " (no study file " + file.string() + ", and the database holds no study " +
                                  name + ")");
      continue;
    }
    const study::Study& st = *found;
    std::vector<std::string> ids;
    for (const auto& j : st.jobs) ids.push_back(j.id);
    db::StateCounts counts;
    for (const auto& [id, s] : db::states_of(d, ids)) counts.add(s);
    const std::size_t done = counts[db::JobState::done], stalled = counts[db::JobState::stalled];
    c.total += ids.size();
    c.done += done;
    c.stalled += stalled;
    if (done + stalled < ids.size())
      c.studies_missing.push_back(name + " (" + std::to_string(ids.size() - done - stalled) + " of " +
                                  std::to_string(ids.size()) + " jobs not done: granstudy run " + file.string() + ")");
  }
  return c;
}

}  // namespace

std::string query_text(const std::string& name) {
  for (const auto& q : kQueries)
    if (q.name == name) return std::string(q.sql);
  throw std::invalid_argument("no query db/queries/" + name + ".sql");
}

namespace {
// Done jobs whose results cannot be read are in no figure, and said.
void leave_out_unreadable(db::Database& d, std::FILE* out) {
  const auto bad = db::leave_out_unreadable(d);
  if (bad.empty()) return;
  std::fprintf(out, "%s left out: their results cannot be read (db/stored_values.hpp):\n%s",
               common::count_of(bad.size(), "done job").c_str(), db::describe(bad).c_str());
}

void print_stalled(const FigureOptions& opt, const Completeness& c) {
  if (c.stalled > 0)
    std::fprintf(opt.out, " (%zu stalled job%s left out: granstudy status lists why)", c.stalled,
                 c.stalled == 1 ? "" : "s");
}
}  // namespace

int draw(const std::string& name, const FigureOptions& opt) {
  const Figure& f = find_figure(name);
  if (!opt.beside.empty() && !f.beside)
    throw std::invalid_argument("--beside: " + name + " draws no second study (figures 2, 3, 4, 5, 8 and 9 do)");
  db::Database d(opt.db_path, db::OpenMode::read_only);
  require_beside(d, opt);
  leave_out_unreadable(d, opt.out);
  fs::create_directories(opt.out_dir);
  Context cx = context(d, f, opt);
  const Completeness c = completeness(d, opt, studies_needed(f, opt));
  if (!f.draw(cx)) {
    std::fprintf(opt.out, "%s: no done jobs yet", name.c_str());
    for (const auto& m : c.studies_missing) std::fprintf(opt.out, "; %s", m.c_str());
    std::fprintf(opt.out, "\n");
    return 1;
  }
  save_fits(cx, name);
  std::fprintf(opt.out, "%s: wrote %s/%s.{csv,png,svg}", name.c_str(), opt.out_dir.c_str(), name.c_str());
  if (!c.studies_missing.empty()) {
    std::fprintf(opt.out, " from %zu of %s; missing:", c.done, common::count_of(c.total, "job").c_str());
    for (const auto& m : c.studies_missing) std::fprintf(opt.out, " %s", m.c_str());
  }
  print_stalled(opt, c);
  if (!cx.beside.empty()) {
    const Completeness cb = completeness(d, opt, split_studies(cx.beside, "--beside"));
    std::fprintf(opt.out, "; beside it, lighter: %s (%zu of %s done)", cx.beside.c_str(), cb.done,
                 common::count_of(cb.total, "job").c_str());
  }
  std::fprintf(opt.out, "\n");
  return 0;
}

int draw_all(const FigureOptions& opt) {
  db::Database d(opt.db_path, db::OpenMode::read_only);
  require_beside(d, opt);  // (drawn beside figures 2, 3, 4, 5, 8 and 9; the others alone)
  leave_out_unreadable(d, opt.out);
  fs::create_directories(opt.out_dir);
  int drawn = 0;
  for (const Figure& f : kFigures) {
    const std::string name(f.name);
    const Completeness c = completeness(d, opt, studies_needed(f, opt));
    if (!c.studies_missing.empty()) {
      std::fprintf(opt.out, "%s: not drawn, missing jobs:", name.c_str());
      for (const auto& m : c.studies_missing) std::fprintf(opt.out, " %s", m.c_str());
      std::fprintf(opt.out, "\n");
      continue;
    }
    Context cx = context(d, f, opt);
    if (f.draw(cx)) {
      save_fits(cx, name);
      std::fprintf(opt.out, "%s: wrote %s/%s.{csv,png,svg}", name.c_str(), opt.out_dir.c_str(), name.c_str());
      print_stalled(opt, c);
      if (!opt.beside.empty() && !f.beside) std::fprintf(opt.out, " (nothing beside it: %s draws one study)", name.c_str());
      std::fprintf(opt.out, "\n");
      ++drawn;
    }
  }
  return drawn > 0 ? 0 : 1;
}

}  // namespace granstudy::figures
