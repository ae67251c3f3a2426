#include "report/report.hpp"
#include "common/text.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "common/files.hpp"
#include "report/accuracy.hpp"
#include "report/claims.hpp"
#include "report/judging.hpp"
#include "report/plots.hpp"
#include "report/svg.hpp"

namespace granstudy::report {

namespace {

namespace fs = std::filesystem;

// A claim judged at both scales (issue 52): `outcome` is the headline, the
// paper's scale once its planned seeds are done at every point the test
// names, until then today's.
struct Judged {
  const Claim* claim;
  Outcome outcome;           // the headline's
  Outcome today, paper;      // N = 5000 in 10 d × 10 d; N = 20 000 in 20 d × 20 d
  bool paper_decided = false;  // the paper's scale has its planned seeds at every point the test names
  const char* headline_scale() const { return paper_decided ? "20 d" : "10 d"; }
};

// The finite-size line: the test's number at the paper's scale minus today's.
std::string finite_size_text(const Judged& j) {
  if (!j.today.estimate || !j.paper.estimate) return "";
  const Estimate e = estimate_difference(*j.paper.estimate, *j.today.estimate);
  // Decimals for two significant figures of the error, the interval's ends to the same.
  const int digits = std::isfinite(e.se) && e.se > 0
                         ? std::clamp(1 - static_cast<int>(std::floor(std::log10(e.se))), 0, 8) : 4;
  std::string o = j.today.estimate_name;
  o += " at 20 d − at 10 d = ";
  o += judging::pm(e.value, e.se, digits);
  o += " (95 % t-interval ";
  o += judging::interval_text(t_interval(e, 0.95), digits);
  o += ", ";
  o += judging::dof_text(e.dof);
  o += ")";
  return o;
}

std::string paper_scale_text(const Judged& j) {
  if (j.paper.verdict == Verdict::not_run) {
    std::string o = "not run at N = 20 000 in 20 d × 20 d (`studies/paper_*.json`)";
    if (!j.paper.note.empty()) o += ": " + j.paper.note;  // what it needs, in the 10 d studies' names
    return o;
  }
  std::string o = to_string(j.paper.verdict);
  if (!j.paper.ours.empty()) o += "; ours " + j.paper.ours;
  if (!j.paper.statistic.empty()) o += "; " + j.paper.statistic;
  if (!j.paper.scale.empty()) o += "; " + j.paper.scale;
  if (!j.paper.note.empty()) o += "; " + j.paper.note;
  return o;
}

std::string html_escape(const std::string& s) { return xml_escape(s); }

std::string md_cell(const std::string& s) {
  std::string o;
  for (char c : s) o += c == '|' ? std::string("\\|") : std::string(1, c);
  return o;
}

const char* kRules =
    "The policy is docs/reproduction.md's \"How a claim is judged\" (revision 2, fixed on 2026-12-24 before any "
    "new seed ran; what it changed, claim by claim, is tabled there). Each claim plans its seeds a point (4, more "
    "where the effect is small) and reads seeds 1 … n of each point only, a stalled seed replaced by the next: a "
    "point with fewer done is **open**, and further seeds are shown, never counted, so adding seeds cannot move a "
    "verdict. Seed statistics use Student's t on n − 1 degrees of freedom; a difference is paired by seed where "
    "the two points differ in one parameter (the same seed: the same start and bed), else Welch's; bars are the "
    "two-sided 95 % t-interval. A value against the paper's: reproduced when the interval of ours − paper holds 0 "
    "(the paper's error taken as exact; where it states none, half a unit of its last digit). An equality "
    "(\"saturates\", \"identical within fluctuations\", \"z = 6\") is an equivalence test with a tolerance from "
    "the paper: reproduced when the 90 % interval lies inside ± the tolerance, not reproduced when the 95 % "
    "interval lies wholly outside it, open otherwise. A fit is judged by "
    "the χ² of the paper's curve against our points and by the joint test of the fitted parameters against the "
    "paper's with the fit's covariance, both at p ≥ 0.05 — never one parameter at a time. A qualitative statement "
    "is judged through the stated proxy. Verdicts: **reproduced** (the bar is met), **not reproduced** (it is "
    "not), **open** (the data cannot decide yet: a point short of its planned seeds, a fit whose exponent the "
    "points do not bound, an equivalence neither shown nor refuted, a job whose results cannot be read), "
    "**not run** (no done job the claim needs). Every number is read from per-seed rows of the databases "
    "named below (done jobs only; stalled jobs are left out as in the figures, and counted: below, and in the "
    "scale of each claim whose points they belong to, by seed); a job's identity is its parameters, so a job "
    "shared by two studies is read once. Each claim is judged at two scales, today's N = 5000 in 10 d × 10 d and "
    "the paper's N = 20 000 in 20 d × 20 d (the same pile height), by the same test: the table gives both "
    "verdicts, and the headline is the paper's scale once its planned seeds are done at every point its test "
    "names, until then today's, marked (10 d) (a claim over several points with some not run at a scale is open "
    "there, naming them); each claim's section gives the other scale and, where the test reads one number, the finite-size "
    "line (that number at 20 d minus at 10 d, with its 95 % t-interval).";

std::string sources_text(const Data& d) {
  std::map<std::string, int> per_study;
  for (const auto& j : d.jobs)
    for (const auto& s : j.studies) ++per_study[s];
  std::string o = "Read from ";
  for (std::size_t i = 0; i < d.sources.size(); ++i)
    o += (i ? ", " : "") + std::string("`") + fs::path(d.sources[i]).filename().string() + "`";
  o += ": " + common::count_of(d.jobs.size(), "done job") + " (";
  bool first = true;
  for (const auto& [s, n] : per_study) {
    o += (first ? "" : ", ") + s + " " + std::to_string(n);
    first = false;
  }
  o += ")";
  if (!d.unreadable.empty()) {
    o += "; " + std::to_string(d.unreadable.size()) + " done " + (d.unreadable.size() == 1 ? "job" : "jobs") +
         " whose results cannot be read left out, a claim that reads one open (";
    for (std::size_t k = 0; k < d.unreadable.size() && k < 10; ++k)
      o += (k ? "; " : "") + d.unreadable[k].job_id + " of `" + fs::path(d.unreadable[k].source).filename().string() +
           "`: " + d.unreadable[k].why;
    if (d.unreadable.size() > 10) o += "; and " + std::to_string(d.unreadable.size() - 10) + " more";
    o += ")";
  }
  if (d.stalled.empty()) return o + ".";
  std::map<std::string, int> stalled_per_study;
  for (const auto& j : d.stalled)
    for (const auto& s : j.studies) ++stalled_per_study[s];
  o += "; " + std::to_string(d.stalled.size()) + " stalled " + (d.stalled.size() == 1 ? "job" : "jobs") +
       " left out (";
  first = true;
  for (const auto& [s, n] : stalled_per_study) {
    o += (first ? "" : ", ") + s + " " + std::to_string(n);
    first = false;
  }
  return o + "; each claim's scale names those of its points).";
}

std::string counts_text(const std::vector<Judged>& js) {
  std::map<Verdict, int> n;
  for (const auto& j : js) ++n[j.outcome.verdict];
  std::string o = std::to_string(js.size()) + " claims: ";
  bool first = true;
  for (Verdict v : {Verdict::reproduced, Verdict::not_reproduced, Verdict::open, Verdict::not_run}) {
    o += (first ? "" : ", ") + std::to_string(n[v]) + " " + to_string(v);
    first = false;
  }
  return o + ".";
}

// The studies whose jobs the "not run" claims wait for, in claim order, and how to bring them in.
std::vector<std::string> missing_studies(const std::vector<Judged>& js) {
  std::vector<std::string> out;
  for (const auto& j : js) {
    if (j.outcome.verdict != Verdict::not_run) continue;
    std::string list = j.claim->study;
    for (std::size_t at = 0; at <= list.size();) {
      const auto comma = list.find(", ", at);
      const std::string name = list.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
      if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
      if (comma == std::string::npos) break;
      at = comma + 2;
    }
  }
  return out;
}

// The scene every claim reads (analysis.hpp `scene`), said once at the top and in each test.
const char* kScene =
    "N = 5000 grains in 10 d × 10 d (or the paper's N = 20 000 in 20 d × 20 d), φⁱ = 0.13 (figure 9: its five φⁱ), "
    "Hooke contacts (the Hertz claims: Hertz), poured from rest under gravity onto the rough bed (the flow-arrest "
    "claims: onto the incline), dt_factor 0.05, the Verlet skin 0.1 d, a KE check every 1000 steps and the stall rule at 100 √(d/g) (Hertz, and every job at the paper's scale: 300, a pile done under 100 the same job, rule b), the bulk "
    "4 d from the bed and from the surface; μ, ε, k_n and ke_stop as each test names them";

// A database that holds none of the claims' scenes gets one line saying so
// and what it holds instead: the claims are "not run", and this says why.
std::string foreign_scenes_text(const Data& d) {
  std::map<std::string, int> held;
  for (const auto& j : d.jobs) {
    const double n = j.num("N"), lx = j.num("Lx"), ly = j.num("Ly");
    if ((n == 5000 && lx == 10 && ly == 10) || (n == 20000 && lx == 20 && ly == 20)) return "";
    char b[96];
    std::snprintf(b, sizeof b, "N = %g in %g d × %g d, φⁱ = %g", n, lx, ly, j.num("phi_i"));
    ++held[b];
  }
  if (held.empty()) return "";
  std::string o = "None of these databases' done jobs is of the scene the claims read (" + std::string(kScene) +
                  "): they hold ";
  std::size_t k = 0;
  for (const auto& [scene, n] : held) {
    if (k == 6) {
      o += "; and " + std::to_string(held.size() - 6) + " more scenes";
      break;
    }
    o += (k++ ? "; " : "") + scene + " (" + std::to_string(n) + (n == 1 ? " job)" : " jobs)");
  }
  return o + ". Every claim is therefore not run; the studies that run the claims' scene are in studies/ (each "
             "claim names its own).";
}

std::string completing_text(const std::vector<Judged>& js) {
  const auto names = missing_studies(js);
  if (names.empty()) return "";
  std::string o = "Claims not run wait for the done jobs of ";
  for (std::size_t i = 0; i < names.size(); ++i) o += (i ? ", " : "") + std::string("`") + names[i] + "`";
  return o + ". To bring a study in: `granstudy run studies/NAME.json` (into ./granstudy.db), then "
             "`granstudy report --db granstudy.db` with a `--db` for each results file to read beside it "
             "(the report goes to ./granstudy-report).";
}

std::string markdown(const Data& d, const std::vector<Judged>& js, const std::vector<ReportFigure>& figs,
                     const AccuracyStudy& accuracy) {
  std::ostringstream o;
  o << "# The paper, judged by the data\n\n"
    << "Silbert, Ertaş, Grest, Halsey, Levine, \"Geometry of frictionless and frictional sphere packings\", "
       "PRE 65, 031304 (2002), against granstudy's jobs. Written by `granstudy report`; do not edit by hand.\n\n"
    << sources_text(d) << "\n\n";
  if (const std::string f = foreign_scenes_text(d); !f.empty()) o << f << "\n\n";
  o << "**" << counts_text(js) << "**";
  if (const std::string c = completing_text(js); !c.empty()) o << " " << c;
  o << "\n\n## How a claim is judged\n\n" << kRules << "\n\n"
    << "## Claims\n\n| claim | the paper | ours | test → outcome | 10 d | 20 d | verdict |\n"
    << "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& j : js) {
    const Claim& c = *j.claim;
    o << "| " << md_cell(c.figure + ": " + c.statement) << " [›](#" << c.id << ") | " << md_cell(c.paper) << " | "
      << md_cell(j.outcome.ours.empty() ? "—" : j.outcome.ours) << " | "
      << md_cell(j.outcome.statistic.empty() ? "—" : j.outcome.statistic) << " | " << to_string(j.today.verdict)
      << " | " << to_string(j.paper.verdict) << " | **" << to_string(j.outcome.verdict) << "** ("
      << j.headline_scale() << ") |\n";
  }
  o << "\n## Each claim\n\n";
  for (const auto& j : js) {
    const Claim& c = *j.claim;
    const Outcome& r = j.outcome;
    o << "### <a id=\"" << c.id << "\"></a>" << c.id << " — " << to_string(r.verdict) << " (" << j.headline_scale()
      << ")\n\n"
      << "- **The paper** (" << c.figure << "): " << c.statement << "; " << c.paper << ".\n"
      << "- **Test** (study `" << c.study << "`): " << c.test << "; " << c.planned_seeds
      << " seeds planned a point. Scene: " << kScene << ".\n";
    if (!r.ours.empty()) o << "- **Ours**: " << r.ours << ".\n";
    if (!r.statistic.empty()) o << "- **Outcome**: " << r.statistic << ".\n";
    if (!r.scale.empty()) o << "- **Scale**: " << r.scale << ".\n";
    if (!r.note.empty()) o << "- **Note**: " << r.note << ".\n";
    o << "- **History**: " << c.history << ".\n";
    for (const auto& s : r.sensitivity) o << "- **Sensitivity**: " << s << ".\n";
    if (j.paper_decided) o << "- **At 10 d** (N = 5000 in 10 d × 10 d): " << to_string(j.today.verdict) << "; ours " << j.today.ours << ".\n";
    else o << "- **At the paper's scale**: " << paper_scale_text(j) << ".\n";
    if (const std::string f = finite_size_text(j); !f.empty()) o << "- **Finite-size line**: " << f << ".\n";
    o << "\n";
  }
  o << "## Speed against error\n\n" << accuracy_section(accuracy) << "\n## Figures\n\n";
  for (const auto& f : figs) o << "![" << f.name << "](figures/" << f.name << ".svg)\n\n" << f.caption << "\n\n";
  return o.str();
}

const char* kStyle =
    "body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;line-height:1.4;color:#111}"
    "table{border-collapse:collapse;font-size:90%}td,th{border:1px solid #bbb;padding:4px 6px;vertical-align:top}"
    "th{background:#eee}.reproduced{background:#e3f4e3}.not-reproduced{background:#fbe0dc}"
    ".open{background:#fff4d6}.not-run{background:#eee}figure{margin:1.5em 0}figcaption{font-size:90%}"
    "ul{padding-left:1.2em}";

// The markdown's bold (**) and code (`) marks of an escaped text as HTML.
std::string inline_marks_to_html(std::string text) {
  for (const auto& [from, open, close] : {std::tuple{std::string("**"), "<strong>", "</strong>"},
                                          std::tuple{std::string("`"), "<code>", "</code>"}}) {
    bool in = false;
    for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at)) {
      const std::string tag = in ? close : open;
      text.replace(at, from.size(), tag);
      at += tag.size();
      in = !in;
    }
  }
  return text;
}

std::string css_class(Verdict v) {
  std::string s = to_string(v);
  for (char& c : s)
    if (c == ' ') c = '-';
  return s;
}

std::string html(const Data& d, const std::vector<Judged>& js, const std::vector<ReportFigure>& figs,
                 const AccuracyStudy& accuracy) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<title>The paper, judged by the data</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n"
    << "<h1>The paper, judged by the data</h1>\n"
    << "<p>Silbert, Ertaş, Grest, Halsey, Levine, “Geometry of frictionless and frictional sphere packings”, PRE 65, "
       "031304 (2002), against granstudy’s jobs. Written by <code>granstudy report</code>.</p>\n"
    << "<p>" << inline_marks_to_html(html_escape(sources_text(d))) << "</p>\n";
  if (const std::string f = foreign_scenes_text(d); !f.empty()) o << "<p>" << html_escape(f) << "</p>\n";
  o << "<p><strong>" << html_escape(counts_text(js))
    << "</strong>";
  if (const std::string c = completing_text(js); !c.empty()) {
    o << " " << inline_marks_to_html(html_escape(c));
  }
  o << "</p>\n<h2>How a claim is judged</h2>\n<p>";
  const std::string rules = inline_marks_to_html(html_escape(kRules));
  o << rules << "</p>\n<h2>Claims</h2>\n<table>\n<tr><th>claim</th><th>the paper</th><th>ours</th>"
    << "<th>test → outcome</th><th>10 d</th><th>20 d</th><th>verdict</th></tr>\n";
  for (const auto& j : js) {
    const Claim& c = *j.claim;
    o << "<tr class=\"" << css_class(j.outcome.verdict) << "\"><td><a href=\"#" << c.id << "\">"
      << html_escape(c.figure) << "</a>: " << html_escape(c.statement) << "</td><td>" << html_escape(c.paper)
      << "</td><td>" << html_escape(j.outcome.ours.empty() ? "—" : j.outcome.ours) << "</td><td>"
      << html_escape(j.outcome.statistic.empty() ? "—" : j.outcome.statistic) << "</td><td>" << to_string(j.today.verdict)
      << "</td><td>" << to_string(j.paper.verdict) << "</td><td><strong>" << to_string(j.outcome.verdict)
      << "</strong> (" << j.headline_scale() << ")</td></tr>\n";
  }
  o << "</table>\n<h2>Each claim</h2>\n";
  for (const auto& j : js) {
    const Claim& c = *j.claim;
    const Outcome& r = j.outcome;
    o << "<h3 id=\"" << c.id << "\">" << c.id << " — " << to_string(r.verdict) << " (" << j.headline_scale()
      << ")</h3>\n<ul>\n"
      << "<li><strong>The paper</strong> (" << html_escape(c.figure) << "): " << html_escape(c.statement) << "; "
      << html_escape(c.paper) << ".</li>\n"
      << "<li><strong>Test</strong> (study <code>" << html_escape(c.study) << "</code>): " << html_escape(c.test)
      << "; " << c.planned_seeds << " seeds planned a point. Scene: " << html_escape(kScene) << ".</li>\n";
    if (!r.ours.empty()) o << "<li><strong>Ours</strong>: " << html_escape(r.ours) << ".</li>\n";
    if (!r.statistic.empty()) o << "<li><strong>Outcome</strong>: " << html_escape(r.statistic) << ".</li>\n";
    if (!r.scale.empty()) o << "<li><strong>Scale</strong>: " << html_escape(r.scale) << ".</li>\n";
    if (!r.note.empty()) o << "<li><strong>Note</strong>: " << html_escape(r.note) << ".</li>\n";
    o << "<li><strong>History</strong>: " << html_escape(c.history) << ".</li>\n";
    for (const auto& s : r.sensitivity) o << "<li><strong>Sensitivity</strong>: " << html_escape(s) << ".</li>\n";
    if (j.paper_decided)
      o << "<li><strong>At 10 d</strong> (N = 5000 in 10 d × 10 d): " << to_string(j.today.verdict) << "; ours "
        << html_escape(j.today.ours) << ".</li>\n";
    else
      o << "<li><strong>At the paper's scale</strong>: " << inline_marks_to_html(html_escape(paper_scale_text(j)))
        << ".</li>\n";
    if (const std::string f = finite_size_text(j); !f.empty())
      o << "<li><strong>Finite-size line</strong>: " << html_escape(f) << ".</li>\n";
    o << "</ul>\n";
  }
  o << "<h2>Speed against error</h2>\n";
  // (The section's table as rows, its prose as paragraphs.)
  std::istringstream lines(accuracy_section(accuracy));
  bool in_table = false;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("| ---", 0) == 0) continue;
    if (line.rfind("| ", 0) == 0) {
      if (!in_table) o << "<table>\n";
      in_table = true;
      o << "<tr>";
      // (Cells split at each bar, trimmed: an empty cell is an empty cell. No cell holds a bar.)
      for (std::size_t at = 1, bar; (bar = line.find('|', at)) != std::string::npos; at = bar + 1) {
        std::string cell = line.substr(at, bar - at);
        cell.erase(0, cell.find_first_not_of(' '));
        cell.erase(cell.find_last_not_of(' ') + 1);
        o << "<td>" << inline_marks_to_html(html_escape(cell)) << "</td>";
      }
      o << "</tr>\n";
      continue;
    }
    if (in_table) o << "</table>\n", in_table = false;
    if (!line.empty()) o << "<p>" << inline_marks_to_html(html_escape(line)) << "</p>\n";
  }
  if (in_table) o << "</table>\n";
  o << "<h2>Figures</h2>\n";
  for (const auto& f : figs)
    o << "<figure id=\"figure-" << f.name << "\">\n" << f.svg << "<figcaption>" << html_escape(f.caption)
      << "</figcaption>\n</figure>\n";
  o << "</body>\n</html>\n";
  return o.str();
}

}  // namespace

int write_report(const ReportOptions& opt) {
  if (opt.db_paths.empty()) throw std::runtime_error("report needs at least one database (--db FILE)");
  if (opt.out_dir.empty()) throw std::runtime_error("--out: an empty directory name (give the directory to write)");
  // Not into the folders the product's code and tests live in (report/ is this
  // library's own): the page goes beside them, never over them.
  {
    std::error_code ec;
    const fs::path out = fs::weakly_canonical(fs::absolute(opt.out_dir), ec);
    const fs::path source = fs::weakly_canonical(GRANSTUDY_SOURCE_DIR, ec);
    for (const char* folder : {"engine", "common", "study", "db", "figures", "report", "runner", "cli", "bench", "tests",
                               "cmake", "scripts", "docs", ".ci", ".git"}) {
      const fs::path inside = source / folder;
      const auto [end, _] = std::mismatch(inside.begin(), inside.end(), out.begin(), out.end());
      if (!ec && end == inside.end()) {
        std::string why = "--out ";  // (built by appends: GCC 12 warns falsely on "literal" + string here)
        why += opt.out_dir;
        why += " is inside the source tree's ";
        why += folder;
        why += "/ folder, where granstudy's own files live: write the report elsewhere (the default is "
               "./granstudy-report)";
        throw std::runtime_error(why);
      }
    }
  }
  // Every place the page goes is checked before anything is written.
  const fs::path dir(opt.out_dir);
  for (const fs::path& f : {dir, dir / "figures"})
    if (std::error_code ec; fs::exists(f, ec) && !fs::is_directory(f, ec))
      throw std::runtime_error(f.string() + " is a file, not a directory: the report cannot be written there");
  for (const fs::path& f : {dir / "report.md", dir / "report.html"})
    if (const std::string kind = common::not_regular_file_kind(f.string()); !kind.empty())
      throw std::runtime_error(f.string() + " is " + kind + ": the report cannot be written there");
  const Data d = load(opt.db_paths);
  for (const auto& u : d.unreadable)
    std::fprintf(opt.out, "report: job %s of %s left out: %s\n", u.job_id.c_str(), u.source.c_str(), u.why.c_str());
  // Each claim at both scales (issue 52): today's N = 5000 in 10 d × 10 d,
  // and the paper's N = 20 000 in 20 d × 20 d read as today's scene.
  const Data paper_scale = at_scale(d, 20000, 20.0, 20.0, kPaperScaleStallTime);
  std::vector<Judged> js;
  std::map<int, Data> planned_today, planned_paper;  // the data as each plan reads it (rule b), once per seed count
  for (const Claim& c : claims()) {
    Judged j{&c, {}, {}, {}, false};
    bool short_today = false, short_paper = false;
    j.today = judge_claim(c, d, planned_today, short_today);
    j.paper = judge_claim(c, paper_scale, planned_paper, short_paper);
    j.paper_decided = j.paper.verdict != Verdict::not_run && !short_paper && !j.paper.parts_missing;
    j.outcome = j.paper_decided ? j.paper : j.today;
    js.push_back(j);
    std::fprintf(opt.out, "%-32s %-15s %s\n", c.id.c_str(), to_string(js.back().outcome.verdict),
                 js.back().outcome.statistic.c_str());
  }
  // (The page says it too; a terminal's user sees why every claim is "not run" without opening it.)
  if (const std::string f = foreign_scenes_text(d); !f.empty()) std::fprintf(opt.out, "report: %s\n", f.c_str());
  auto figs = report_figures(d);
  const AccuracyStudy accuracy = speed_against_error(d);
  for (auto& f : accuracy_figures(accuracy)) figs.push_back(std::move(f));
  fs::create_directories(dir / "figures");
  for (const auto& f : figs) common::write_atomically((dir / "figures" / (f.name + ".svg")).string(), f.svg);
  // An earlier report's figures that this one does not draw would be read as its own: they go.
  std::size_t stale = 0;
  for (const auto& e : fs::directory_iterator(dir / "figures")) {
    const std::string name = e.path().stem().string();
    const bool ours = std::any_of(figs.begin(), figs.end(), [&](const ReportFigure& f) { return f.name == name; });
    if (e.path().extension() == ".svg" && e.is_regular_file() && !ours && fs::remove(e.path())) ++stale;
  }
  if (stale > 0)
    std::fprintf(opt.out, "report: removed %s of an earlier report from %s\n",
                 common::count_of(stale, "figure").c_str(), (dir / "figures").string().c_str());
  common::write_atomically((dir / "report.md").string(), markdown(d, js, figs, accuracy));
  common::write_atomically((dir / "report.html").string(), html(d, js, figs, accuracy));
  std::fprintf(opt.out, "report: %s, %s and %zu figures in %s\n", (dir / "report.md").string().c_str(),
               (dir / "report.html").string().c_str(), figs.size(), (dir / "figures").string().c_str());
  return 0;
}

}  // namespace granstudy::report
