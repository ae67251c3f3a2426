// The one list of granstudy's commands: name, one-line summary, help, handler.
// `granstudy --help`, `granstudy help CMD`, `granstudy CMD --help`, the
// dispatch in main.cpp and the README's command table
// (`granstudy help --markdown`, checked by the test cli.readme_command_table)
// are all made from it.
#include "cli/commands.hpp"

#include <cstdio>
#include <string>

namespace granstudy::cli {

namespace {

constexpr const char* kRunHelp =
    "usage: granstudy run STUDY.json [--db FILE] [--jobs N] [--dry-run] [--retry-failed] [--retry-stalled]\n"
    "                     [--checkpoint-every SECONDS] [--progress-every SECONDS] [--quiet]\n"
    "                     [--shard I/N] [--manifest FILE] [--slurm-requeue MAX]\n"
    "\n"
    "Expands the study into jobs and runs those not done yet, up to --jobs at once (default: the\n"
    "hardware threads), each on its own single-threaded engine. Results go to the SQLite database\n"
    "(default $GRANSTUDY_DB, else ./granstudy.db). Interrupted jobs resume from their last\n"
    "checkpoint (every --checkpoint-every seconds, default 60); failed jobs run again only with\n"
    "--retry-failed, stalled ones (their results removed) only with --retry-stalled, both from step 0.\n"
    "SIGINT/SIGTERM/SIGUSR1 checkpoint the running jobs and exit (130/143/138). Each running job's\n"
    "step, KE, rate and ETA (what `status` shows) are written from its first KE check on and then\n"
    "every --progress-every seconds (default 2; 0: with the checkpoints only).\n"
    "\n"
    "--shard I/N (0 <= I < N): only the jobs of shard I of N, split by estimated cost\n"
    "(N sqrt(k_n) / dt_factor, twice for mu = 0), the same split whatever has run; the database gets a\n"
    "rollback journal, safe on a network filesystem. With --dry-run it lists the shard's jobs.\n"
    "--manifest FILE: refuse to run if the study's jobs differ from those `slurm submit` recorded.\n"
    "--slurm-requeue MAX (what `granstudy slurm submit` writes into its array script): on SIGUSR1,\n"
    "Slurm's time-limit warning, checkpoint, requeue this array task (scontrol requeue) unless it\n"
    "was requeued MAX times already, and exit 0; any running job in the file is this task's own.\n"
    "\n"
    "Exit status: 0 every job ended done or stalled (or requeued), 1 some failed or unfinished, 2 bad input,\n"
    "130/143/138 stopped by SIGINT/SIGTERM/SIGUSR1.\n";

constexpr const char* kStatusHelp =
    "usage: granstudy status [--db FILE] [STUDY.json | STUDY]\n\n"
    "Jobs by state, per study (or one study: its file, or the name the database holds), running jobs'\n"
    "step, KE, rate and ETA as their owners last wrote them (or that their owner is gone), paused\n"
    "jobs, and why failed or stalled ones ended.\n";

constexpr const char* kQueryHelp =
    "usage: granstudy query [--db FILE] \"SQL\" [--format csv|tsv|json|table]\n\n"
                "Runs one SQL statement that only reads (SELECT, WITH, read-only pragmas such as table_info;\n"
                "no ATTACH, VACUUM INTO or writes: exit 2) on the database opened read-only\n"
                "(default format: table on a terminal, csv otherwise; a table shows reals to 6 significant\n"
                "digits, csv, tsv and json every digit). SQL that begins with a \"-- comment\" is SQL, not an\n"
                "option; after a bare -- every argument is SQL.\n";

constexpr const char* kExportHelp =
    "usage: granstudy export JOB [--db FILE] [--format lammps-dump|csv] [--out FILE]\n\n"
                "Writes a job's final configuration. JOB is its identity hash or a unique prefix of it.\n"
                "The LAMMPS dump (ITEM: ATOMS id type x y z radius vx vy vz, %.17g) opens in OVITO. With\n"
                "--out FILE, FILE.granstudy.json beside it holds the job's parameters (its bulk margins\n"
                "among them), which `granstudy measure FILE` reads.\n";

constexpr const char* kSlurmHelp =
    "usage: granstudy slurm submit STUDY.json --dir D --shards N [--partition P] [--time HH:MM:SS]\n"
    "                      [--cpus-per-task C] [--max-running M] [--signal-lead S]\n"
    "                      [--checkpoint-every SECONDS] [--max-requeues R] [--account A] [--qos Q]\n"
    "                      [--mem M] [--sbatch-arg ARG]... [--binary PATH] [--dry-run]\n"
    "       granstudy slurm status D\n"
    "       granstudy slurm resubmit D [--dry-run]\n"
    "\n"
    "submit: splits the study into N shards balanced by estimated cost, writes D/manifest.json (the\n"
    "shard of every job) and D/array.sbatch (a job array, one task per shard: granstudy run --shard\n"
    "on C cores into D/shards/shard-I.db, at most M tasks at once, USR1 S seconds (default 300)\n"
    "before the time limit), submits it with sbatch and prints the array job id. At USR1 a task\n"
    "checkpoints and requeues itself, at most R times (default 100). --account, --qos, --mem and each\n"
    "--sbatch-arg (repeatable: --sbatch-arg=--constraint=avx512) become #SBATCH lines of the script\n"
    "(read as sbatch reads the line: long options or their abbreviations, short ones, several in one;\n"
    "those granstudy writes itself are refused in every form: --array, --cpus-per-task, --job-name,\n"
    "--ntasks, --no-requeue, --open-mode, --output, --partition, --requeue, --signal, --time). No value\n"
    "may hold a line break. --binary PATH: the granstudy the tasks run (a copy kept beside the study's\n"
    "database, docs/cluster.md; default: this one). --dry-run prints the split and the script and\n"
    "writes nothing. The split\n"
    "shows each shard's share and, where the study file states estimated_cpu_hours, its CPU hours\n"
    "and wall hours on C cores (to choose --time).\n"
    "status: per shard, jobs done / running / pending / failed (from the shard files) and the task's\n"
    "Slurm state (squeue; sacct where the cluster keeps accounting).\n"
    "resubmit: submits again the shards that are not finished and not in the queue.\n"
    "Then: granstudy merge D/shards/shard-*.db --into study.db\n"
    "\n"
    "Exit status: 0 done, 1 sbatch failed, 2 bad input or no Slurm commands on PATH.\n";

constexpr const char* kMergeHelp =
    "usage: granstudy merge SHARD.db... --into OUT.db [--manifest FILE] [--results-only]\n"
    "\n"
    "Merges granstudy databases (the shard files of `granstudy slurm submit`, or any) into OUT.db by\n"
    "job identity: studies, jobs, runs, results, distributions, final grains and checkpoints. Each\n"
    "input must pass integrity_check and have this granstudy's schema version. A job done in two\n"
    "inputs with different results is an error naming it; identical rows merge once, so merging\n"
    "twice changes nothing. OUT.db is written whole or not at all (a temporary, then a rename).\n"
    "--manifest (found by itself beside a shards/ directory): list the jobs of the submitted study\n"
    "that are done in no input.\n"
    "--results-only: OUT.db keeps no ended job's state (final grains, checkpoints): a study's\n"
    "results and distributions in a file small enough to keep beside its figures. figure and query\n"
    "read it; merged into a database it brings its jobs as done, so a resumed study runs only the\n"
    "rest; export and figure 1 need the states. A job not yet ended that a study holds keeps its\n"
    "last checkpoint, so a study in progress continues from it (with a binary of the checkpoint's\n"
    "arithmetic revision).\n"
    "A job done in two files is compared on its results where one of them holds no state, and its\n"
    "distributions on the kinds both hold: a kind measured since (q6) comes from the file that has it.\n"
    "\n"
    "Exit status: 0 merged (and every manifest job done), 1 merged but manifest jobs missing,\n"
    "2 bad input or a conflict (OUT.db unchanged).\n";

constexpr const char* kFigureHelp =
    "usage: granstudy figure NAME|all [--db FILE] [--out DIR] [--studies DIR] [--study NAME[,NAME...]]\n"
    "                        [--beside NAME[,NAME...]]\n\n"
                "Regenerates a figure of the paper from the database: NAME.csv (the query's result),\n"
                "NAME.png and NAME.svg (gnuplot; NAME.gp is the script), NAME.fits.json where there are\n"
                "fits. Names: fig1 ... fig9, accuracy. `all` draws every figure whose jobs are all done\n"
                "and names the studies the others are missing. --out defaults to figures-out, --studies\n"
                "(where the study files are, to know which jobs a figure needs; a study with no file there is\n"
    "read as the database stored it) to studies. --study draws\n"
                "from that study's jobs alone (figure 6 reads fig2 and fig7 without it), e.g. --study quick;\n"
                "a comma list draws from the union of its studies' jobs (a point's seeds run in two studies:\n"
                "--study fig9_tall,rev2_fig7_fig9).\n"
                "--beside draws a second study's series lighter (thin, dashed, pale) beside them, its scale in\n"
                "the legend and the caption (figures 2, 3, 4, 5, 8, 9), e.g. the paper's scale with today's:\n"
                "  granstudy figure fig2 --study paper_fig2 --beside rev2_fig2\n";

constexpr const char* kSimulateHelp =
    "usage: granstudy simulate [--start FILE.data] [--set KEY=VALUE]... [--steps N] [--dump FILE] [--json FILE]\n"
    "                          [--log FILE] [--quiet]\n"
    "\n"
    "Runs one simulation of the paper's protocol (pour onto a rough bed, settle until the\n"
    "kinetic energy per grain is below ke_stop) and prints the measurements of the packing.\n"
    "\n"
    "  --start FILE   start from a LAMMPS data file (atom_style sphere, type 2 = bed);\n"
    "                 N and the box come from the file\n"
    "  --set K=V      set a parameter (repeatable); `granstudy params` lists every key.\n"
    "                 Given both eps and gamma_n, gamma_n wins.\n"
    "  --steps N      run exactly N steps, no stop rule (as LAMMPS' `run N`): the state\n"
    "                 at step N is measured and dumped, exit 0; without it the step budget\n"
    "                 (max_steps) must cover the pour (docs/model.md \"Stopping\")\n"
    "  --dump FILE    write the final configuration as a LAMMPS dump (%.17g)\n"
    "  --json FILE    write parameters, run statistics and measurements as JSON\n"    "  --log FILE     write the run's history as a text table (the KE checks a study job's history\n"
    "                 keeps: step, time, KE per grain, rotational share, contacts per grain, list builds)\n"
    "  --quiet        no progress line\n"
    "\n"
    "Exit status: 0 converged (or N steps run with --steps), 1 not converged (max_steps),\n"
    "stalled or failed (what settled is not a packing, a NaN), 2 bad input.\n";

constexpr const char* kSceneHelp =
    "usage: granstudy scene [--set KEY=VALUE]... --out FILE.data\n\n"
                 "Writes the generated start (bed, poured grains, initial velocities) as a LAMMPS data\n"
                 "file, so that granstudy and LAMMPS can run from the very same start.\n";

constexpr const char* kMeasureHelp =
    "usage: granstudy measure FILE [--box LX LY] [--set KEY=VALUE]... [--bed-type T] [--json F] [--force]\n"
    "\n"
    "Measures a static packing written by any code with granstudy's own measurement code: z, phi_f,\n"
    "P(z), g(r), the near-contact g(h), z and phi profiles, the local bond order q6 (an amorphous\n"
    "pile ~0.40, fcc 0.575, hcp 0.485), contacts and overlaps (the same numbers a study stores).\n"
    "FILE is a LAMMPS text dump (ITEM: ATOMS with id, type, x y z or xs ys zs, and\n"
    "radius or diameter, in any order; vx vy vz optional; the last snapshot counts; the periodic box\n"
    "from its header) or a LAMMPS data file (atom_style sphere). Atoms of --bed-type (default 2) are\n"
    "the fixed bed, whose plane is z = 0. --box overrides the periodic box. --set gives the model\n"
    "parameters the contact forces need (kn, mu, eps ...) and the bulk region (bulk_bottom,\n"
    "bulk_top); force ratios need the tangential history, which a dump does not hold (they come\n"
    "out as if every contact were unstretched).\n"
    "\n"
    "Precision: a contact is an overlap delta > 0, and a settled pile's mean overlap is ~1e-4 d at\n"
    "k_n = 2e5 (1e-6 d at 2e7). A dump's positions are known only to the digits it wrote: LAMMPS'\n"
    "default %g (6 digits) resolves 1e-4 d in a 42 d pile, and z comes out wrong (4.38 for 6.02).\n"
    "measure reads each coordinate column's digits from its grains' values (the digits at which\n"
    "they round-trip: a %g dump re-printed with %.17g is still 6 digits; a column or half the atoms\n"
    "at %g make the dump as coarse) and refuses (exit 2) a dump coarser than a tenth of the\n"
    "packing's mean overlap, warns above a hundredth; --force measures anyway.\n"
    "Write dumps with `dump_modify ID format float %.17g`. A bulk of fewer than 500 grains is\n"
    "warned about (z and phi_f then carry a large sampling error; see bulk_bottom, bulk_top).\n"
    "Beside a dump written by `granstudy export JOB --out FILE`, FILE.granstudy.json holds the job's\n"
    "parameters: measure starts from them (--set over them), so an exported job measures as the\n"
    "job did (its bulk margins), and says which parameters and bulk it used.\n"
    "\n"
    "Exit status: 0 measured, 2 bad input (a one-line error naming the file and line) or a dump\n"
    "too coarse to count contacts.\n";

constexpr const char* kParamsHelp =
    "usage: granstudy params [--json]\n"
    "\n"
    "Lists every parameter key a study or `--set` takes: its name, type and meaning with its\n"
    "default. --json prints the defaults as one JSON object (every key), as a study's jobs store them.\n";

constexpr const char* kStudiesHelp =
    "usage: granstudy studies [--db FILE]\n"
    "\n"
    "Every study in the database: its jobs by state (done, stalled, did not arrest, failed, still to\n"
    "run), the CPU hours of every attempt at them (each attempt's thread CPU seconds; an attempt of a\n"
    "database before schema 6, its wall seconds), beside them the CPU hours its study file estimated\n"
    "(estimated_cpu_hours, as last run; -: none), how many jobs left it since\n"
    "(an edited study file: they are kept in the study_jobs_left table) and when it last ran.\n";

constexpr const char* kForgetHelp =
    "usage: granstudy forget STUDY [--db FILE]\n"
    "\n"
    "Removes a study (by name) and its membership from the database; its jobs and their results\n"
    "stay, in any other study that shares them, else as jobs of no study until `granstudy gc`.\n"
    "Says how many jobs it unlinked.\n";

constexpr const char* kGcHelp =
    "usage: granstudy gc [--db FILE] [--expired] [--dry-run]\n"
    "\n"
    "Deletes the jobs that belong to no study (forgotten, or left by an edited study file) and are\n"
    "not running, with their runs, results, distributions, final grains, checkpoints, history and\n"
    "progress. Lists the jobs of no study left running by an owner that is gone (its lease expired,\n"
    "or its process on this host died); --expired deletes those too. Says what it deletes; --dry-run\n"
    "says what it would delete and deletes nothing.\n";

constexpr const char* kPlotHelp =
    "usage: granstudy plot JOB [--db FILE] [--out PATH]\n"
    "       granstudy plot --study S --x KEY --y COLUMN [--by KEY] [--db FILE] [--out PATH]\n"
    "\n"
    "JOB: a job's history, kinetic energy per grain against time (log y) with ke_stop and the\n"
    "stall window marked, and the contacts per grain (JOB: its identity or a unique prefix;\n"
    "`run --dry-run` lists them). The history holds the engine's state at the KE checks (every\n"
    "one of the first 256, then 128 per octave of steps, and the last): the job_history table.\n"
    "--study: a result column (coordination_number, phi_final, ... : the results table) against a\n"
    "parameter KEY over the study's done jobs, one series per value of --by; each point the mean\n"
    "and standard error over seeds (the jobs of a point must agree in every other parameter).\n"
    "Writes PATH.csv, PATH.png and PATH.svg (and PATH.gp, the gnuplot script); PATH defaults to\n"
    "history-JOB or STUDY-COLUMN-KEY in this directory.\n"
    "\n"
    "Exit status: 0 drawn, 1 nothing to draw yet, 2 bad input.\n";

constexpr const char* kReportHelp =
    "usage: granstudy report [--db FILE]... [--out DIR]\n\n"
    "Judges every claim of the paper from the databases' done jobs (per-seed rows; the claims\n"
    "table is report/claims.cpp: the paper's value, the test, its bar and its planned seeds, by\n"
    "the policy of docs/reproduction.md) and writes DIR/report.md, a self-contained DIR/report.html (figures inlined as\n"
    "SVG: no script, style sheet or font from elsewhere) and DIR/figures/*.svg. Verdicts:\n"
    "reproduced, not reproduced, open (the data cannot decide yet), not run. --db may be given\n"
    "more than once (a job in two files is read once); without it, every studies/results/*.db.\n"
    "--out defaults to ./granstudy-report; a folder of the source tree's code (report/, db/, …)\n"
    "is refused. The committed page: granstudy report --out studies/report (regenerated from\n"
    "the committed results it is the same, byte for byte).\n\n"
    "Exit status: 0 written, 2 bad input (a file that is not a granstudy database, a bad option).\n";

const std::vector<Command> kCommands = {
    {"run", "run a study (a grid of simulations) into the SQLite database, resumably", kRunHelp, cmd_run},
    {"status", "jobs by state, per study, and why failed or stalled ones ended", kStatusHelp, cmd_status},
    {"studies", "every study with its jobs by state and CPU hours", kStudiesHelp, cmd_studies},
    {"forget", "remove a study and its membership (its jobs stay until gc)", kForgetHelp, cmd_forget},
    {"gc", "delete the jobs that belong to no study, and say what goes", kGcHelp, cmd_gc},
    {"query", "one read-only SQL statement on the database, as csv, tsv, json or a table", kQueryHelp, cmd_query},
    {"export", "a job's final configuration as a LAMMPS dump or CSV", kExportHelp, cmd_export},
    {"slurm", "run a study on a Slurm cluster as a job array: submit, status, resubmit", kSlurmHelp, cmd_slurm},
    {"merge", "merge databases (a Slurm array's shard files) into one, by job identity", kMergeHelp, cmd_merge},
    {"plot", "plot a job's history (KE against time) or your own study (a result against a parameter)", kPlotHelp, cmd_plot},
    {"figure", "regenerate a figure of the paper (CSV, PNG, SVG) from the database", kFigureHelp, cmd_figure},
    {"report", "judge every claim of the paper from the database: report.md and a self-contained report.html", kReportHelp, cmd_report},
    {"simulate", "run one pour-and-settle simulation and print its measurements", kSimulateHelp, cmd_simulate},
    {"scene", "write the generated start of a simulation as a LAMMPS data file", kSceneHelp, cmd_scene},
    {"measure", "measure a static packing from a LAMMPS dump or data file (any code's)", kMeasureHelp, cmd_measure},
    {"params", "list every parameter key with its meaning and default", kParamsHelp, cmd_params},
};

}  // namespace

const std::vector<Command>& commands() { return kCommands; }

const Command* find_command(std::string_view name) {
  for (const auto& c : kCommands)
    if (c.name == name) return &c;
  return nullptr;
}

int show_help(std::string_view name) {
  const Command* c = find_command(name);
  std::fputs(c ? c->help : "", stdout);
  return 0;
}

std::string synopsis(const Command& c) {
  // The help's usage lines, "usage: " and the line breaks taken out; several
  // forms (slurm submit / status / resubmit) joined by " / ".
  std::string text(c.help), out;
  std::size_t pos = 0;
  bool first = true;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    std::string line = text.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    pos = end == std::string::npos ? text.size() : end + 1;
    if (line.empty()) break;  // the usage block ends at the first blank line
    const std::size_t lead = line.find_first_not_of(' ');
    line = line.substr(lead);
    if (line.rfind("usage: ", 0) == 0) line = line.substr(7);
    if (line.rfind("granstudy ", 0) == 0) out += first ? "" : " / ";
    else out += " ";
    out += line;
    first = false;
  }
  return out;
}

void print_usage(std::FILE* out) {
  std::fprintf(out, "usage: granstudy COMMAND [options]\n\ncommands:\n");
  for (const auto& c : kCommands) std::fprintf(out, "  %-10s %s\n", std::string(c.name).c_str(), c.summary);
  std::fprintf(out, "\ngranstudy help COMMAND (or granstudy COMMAND --help) shows the options of a command.\n");
}

void print_markdown_table(std::FILE* out) {
  std::fprintf(out, "| command | what |\n| --- | --- |\n");
  for (const auto& c : kCommands) {
    std::string syn;
    for (char ch : synopsis(c)) syn += ch == '|' ? std::string("\\|") : std::string(1, ch);
    std::fprintf(out, "| `%s` | %s |\n", syn.c_str(), c.summary);
  }
}

}  // namespace granstudy::cli
