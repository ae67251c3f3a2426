// granstudy simulate / scene / params.
#include <cmath>
#include <optional>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <fstream>
#include <sstream>
#include <string>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "common/files.hpp"
#include "common/json_input.hpp"
#include "cli/progress.hpp"
#include "engine/measure.hpp"
#include "engine/scene.hpp"
#include "engine/lammps_io.hpp"
#include "engine/simulation.hpp"

namespace granstudy::cli {

namespace {

[[noreturn]] void bad(const std::string& why) { throw UsageError(why); }

// The history as a text table, the columns of the job_history table, their
// names on the first line (no '#': pandas.read_csv(F, sep=r'\s+') names
// the columns from it; gnuplot: `set key autotitle columnhead`).
std::string history_table(const std::vector<Thermo>& rows) {
  std::string out = "step time ke_per_grain rotational_share contacts_per_grain neighbor_builds\n";
  char buf[256];
  for (const Thermo& t : rows) {
    std::snprintf(buf, sizeof buf, "%lld %.10g %.10g %.6g %.6g %lld\n", static_cast<long long>(t.step), t.time,
                  t.ke_per_grain, t.rotational_share, t.contacts_per_grain, static_cast<long long>(t.neighbor_builds));
    out += buf;
  }
  return out;
}

// Every --set KEY=VALUE applied to the defaults.
// Each --set KEY=VALUE over `p`.
SimParams with_sets(const std::vector<std::string>& sets, SimParams p) {
  for (const auto& kv : sets) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) bad("--set expects KEY=VALUE, got '" + kv + "'");
    set_param(p, kv.substr(0, eq), kv.substr(eq + 1));
  }
  return p;
}

SimParams params_from_set(Args& a) { return with_sets(a.values("set"), SimParams{}); }

SimParams params_from(Args& a) {
  SimParams p = params_from_set(a);
  if (auto start = a.value("start"); !start.empty()) p.start = start;
  if (!p.start.empty() && !std::filesystem::exists(p.start))
    throw ParamError("start", p.start, "start file does not exist");
  if (!p.start.empty()) common::require_regular_file(p.start, "the start file");
  validate(p);
  return p;
}

// Fail before a long run, not after it, if an output cannot be written.
void check_writable(const std::string& path) {
  if (path.empty()) return;
  const std::string probe = path + ".tmp";
  std::ofstream out(probe);
  if (!out) bad("cannot write output file '" + path + "'");
  out.close();
  std::filesystem::remove(probe);
}

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

// The packing's numbers, as simulate and measure print them.
void print_packing(const Measurements& m) {
  std::printf("surface height       %.3f d; bulk %.3f .. %.3f d, %lld grains\n", m.surface_height, m.bulk_lo,
              m.bulk_hi, static_cast<long long>(m.n_bulk));
  std::printf("coordination z       %.4f\n", m.coordination_number);
  std::printf("packing fraction     %.4f\n", m.phi_final);
  std::printf("contacts             %lld, mean overlap %.3g d, max %.3g d\n", static_cast<long long>(m.contacts),
              m.mean_overlap, m.max_overlap);
  // Amorphous piles ~0.40; fcc 0.575, hcp 0.485 (engine/measure.hpp).
  std::printf("bond order q6        %.3f (mean over the bulk; ~0.40 amorphous, 0.575 fcc, 0.485 hcp)\n",
              m.bond_order_q6);
}

// `granstudy export --out F` writes F.granstudy.json beside the dump: the
// job's parameters (its bulk margins among them), which `measure F` starts
// from, so that it measures the pile as the job was measured.
struct ExportSidecar {
  std::string path, job_id;
  SimParams params;
};
std::optional<ExportSidecar> read_sidecar(const std::string& file) {
  ExportSidecar s;
  s.path = file + ".granstudy.json";
  if (!std::filesystem::exists(s.path)) return std::nullopt;
  common::require_regular_file(s.path, "the export's parameter file");
  try {
    const nlohmann::json j = nlohmann::json(common::parse_json_input(common::read_file(s.path)));
    if (!j.is_object() || j.value("granstudy_export", 0) != 1 || !j.contains("params") || !j["params"].is_object())
      throw std::runtime_error("not a granstudy export's parameter file (granstudy_export 1, params)");
    s.job_id = j.value("job_id", std::string());
    for (const auto& [k, v] : j["params"].items())
      if (!v.is_null()) set_param_json(s.params, k, v);
  } catch (const std::exception& e) {
    bad(s.path + ": " + e.what() + " (remove it to measure with the defaults and --set)");
  }
  return s;
}

int report_error(const std::exception& e) {
  std::fprintf(stderr, "granstudy: error: %s\n", e.what());
  return 2;
}

}  // namespace

int cmd_simulate(int argc, char** argv) {
  try {
    Args a(argc, argv, 2);
    if (a.flag("help")) return show_help("simulate");
    SimParams p = params_from(a);
    const std::string steps_text = a.value("steps");
    const std::string dump = a.value("dump"), json_out = a.value("json"), log = a.value("log");
    const bool quiet = a.flag("quiet");
    a.finish();
    const bool fixed_steps = !steps_text.empty();
    if (fixed_steps) {
      // Exactly N steps: the budget is N and ke_stop never ends the run.
      try {
        set_param(p, "max_steps", steps_text);
      } catch (const ParamError& e) {
        bad("--steps " + steps_text + ": " + e.why);
      }
      p.ke_stop = std::numeric_limits<double>::min();
      p.stall_time = 0.0;
    } else {
      validate_budget(p);
    }
    check_writable(dump);
    check_writable(json_out);
    check_writable(log);

    Simulation sim(p);
    ProgressLine progress;
    RunControl control;
    std::vector<Thermo> history;  // the rows a study job's history keeps (engine/thermo.hpp)
    control.on_check = [&](const RunProgress& pr) {
      if (history_keeps(pr.step / p.ke_check_every)) history.push_back(pr.thermo);
      if (!quiet)
        progress.update("step " + std::to_string(pr.step) + "  KE/grain " + fmt("%.3e", pr.ke_per_grain) +
                        " (stop < " + fmt("%.1e", pr.ke_stop) + ")  " + fmt("%.0f", pr.steps_per_second) +
                        " steps/s");
      return true;
    };
    RunResult r = sim.run(control);
    progress.done();
    if (history.empty() || history.back().step != sim.steps()) history.push_back(sim.thermo());
    const Measurements m = measure(sim);
    std::string status(to_string(r.status));
    if (fixed_steps && r.status == RunStatus::not_converged) {
      status = "stopped";
      r.reason = "ran the " + std::to_string(r.steps) + " steps asked for (--steps)";
    } else if (r.status == RunStatus::converged) {
      if (std::string why = not_a_packing(m); !why.empty()) {
        status = "failed";
        r.reason = why;
      }
    }
    const bool ok = status == "converged" || status == "stopped";

    nlohmann::json j;
    j["params"] = params_to_json(p);
    j["run"] = {{"status", status},
                {"reason", r.reason},
                {"steps", r.steps},
                {"ke_per_grain", r.ke_per_grain},
                {"wall_s", r.wall_s},
                {"particle_steps_per_s", r.particle_steps_per_s},
                {"n_mobile", sim.state().n_mobile},
                {"n_bed", sim.state().n_bed()},
                {"dt", sim.dt()},
                {"gamma_n", sim.gamma_n()},
                {"gamma_t", sim.gamma_t()},
                {"tangential_forces", sim.tangential_forces()}};
    j["measurements"] = measurements_to_json(m);

    std::printf("status               %s%s%s\n", status.c_str(),
                r.reason.empty() ? "" : ": ", r.reason.c_str());
    std::printf("grains               %zu mobile, %zu bed, box %g x %g\n", sim.state().n_mobile,
                sim.state().n_bed(), sim.state().Lx, sim.state().Ly);
    std::printf("steps                %lld (dt %.4g, gamma_n %.4g, gamma_t %.4g)\n", static_cast<long long>(r.steps),
                sim.dt(), sim.gamma_n(), sim.gamma_t());
    std::printf("wall time            %.2f s, %.3g particle-steps/s\n", r.wall_s, r.particle_steps_per_s);
    print_packing(m);
    if (p.mu > 0) std::printf("sliding contacts     %.4f of bulk contacts (zeta > 0.999)\n", m.sliding_fraction);

    if (!dump.empty()) {
      std::ostringstream os;
      write_dump(os, sim.state(), r.steps);
      common::write_atomically(dump, os.str());
    }
    if (!json_out.empty()) common::write_atomically(json_out, j.dump(1) + "\n");
    if (!log.empty()) common::write_atomically(log, history_table(history));
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    return report_error(e);
  }
}

int cmd_scene(int argc, char** argv) {
  try {
    Args a(argc, argv, 2);
    if (a.flag("help")) return show_help("scene");
    SimParams p = params_from(a);
    const std::string out = a.value("out");
    a.finish();
    if (out.empty()) bad("scene needs --out FILE.data");
    if (!p.start.empty()) bad("scene generates a start; it takes no --start");
    check_writable(out);
    const GrainState s = build_scene(p);
    common::write_atomically(out, lammps_data_text(s));
    std::printf("wrote %s: %zu grains, %zu bed spheres, box %g x %g\n", out.c_str(), s.n_mobile, s.n_bed(), s.Lx,
                s.Ly);
    return 0;
  } catch (const std::exception& e) {
    return report_error(e);
  }
}

int cmd_measure(int argc, char** argv) {
  try {
    Args a(argc, argv, 2);
    if (a.flag("help")) return show_help("measure");
    const std::vector<std::string> sets = a.values("set");  // over the export's parameters, if any (below)
    const std::string json_out = a.value("json");
    const std::string bed_type_text = a.value("bed-type", "2");
    const bool force = a.flag("force");
    const auto box = a.values("box");
    const auto pos = a.positionals();
    a.finish();
    // --box LX LY: LX comes with the option, LY is left among the positionals.
    if (box.size() > 1) bad("--box given twice");
    if (!((box.empty() && pos.size() == 1) || (box.size() == 1 && pos.size() == 2)))
      bad("measure needs exactly one FILE (and --box takes two lengths: --box LX LY)");
    std::size_t file_at = 0;
    if (pos.size() == 2 && !std::filesystem::exists(pos[0]) && std::filesystem::exists(pos[1])) file_at = 1;
    const std::string file = pos[file_at];
    const std::string ly_text = pos.size() == 2 ? pos[1 - file_at] : std::string();
    char* end = nullptr;
    const long bed_type = std::strtol(bed_type_text.c_str(), &end, 10);
    if (*end != '\0' || bed_type < 1) bad("--bed-type " + bed_type_text + ": expected a positive atom type");
    if (!std::filesystem::exists(file)) bad(file + ": no such file");
    common::require_regular_file(file, "the packing file");
    const std::optional<ExportSidecar> sidecar = read_sidecar(file);
    SimParams p = with_sets(sets, sidecar ? sidecar->params : SimParams{});
    check_writable(json_out);
    // A dump starts with ITEM: TIMESTEP; anything else is read as a data file.
    std::string first;
    {
      std::ifstream in(file);
      std::getline(in, first);
    }
    const bool is_dump = first.rfind("ITEM: TIMESTEP", 0) == 0;
    DumpPrecision precision;
    GrainState s = is_dump ? read_lammps_dump(file, static_cast<int>(bed_type), &precision) : read_lammps_data(file);
    if (box.size() == 1) {
      // --box LX LY: the first value came with the option, the second is a positional.
      const auto number = [&](const std::string& t) {
        char* e = nullptr;
        const double x = std::strtod(t.c_str(), &e);
        if (*e != '\0' || !(x > 0) || !std::isfinite(x)) bad("--box " + t + ": expected a length > 0");
        return x;
      };
      s.Lx = number(box[0]);
      s.Ly = number(ly_text);
    }
    p.Lx = s.Lx;
    p.Ly = s.Ly;
    p.N = static_cast<std::int64_t>(s.n_mobile);
    validate(p);
    const Simulation sim(p, std::move(s));
    const Measurements m = measure(sim);
    // Contacts are overlaps > 0: positions coarser than the overlaps miscount them.
    const double coarseness = is_dump && m.mean_overlap > 0 ? precision.resolution / m.mean_overlap : 0.0;
    char precision_line[240] = "";
    if (is_dump)
      std::snprintf(precision_line, sizeof precision_line,
                    "positions written to x %d, y %d, z %d significant digits (as the values round-trip): resolution "
                    "%.2g d, %.2g of the mean overlap %.3g d",
                    precision.column_digits[0], precision.column_digits[1], precision.column_digits[2],
                    precision.resolution, coarseness, m.mean_overlap);
    if (coarseness > 0.1 && !force)
      bad(file + ": " + precision_line +
          ": too coarse to count contacts (over a tenth); write the dump with `dump_modify ID format float %.17g`, "
          "or pass --force");
    if (coarseness > 0.01)
      std::fprintf(stderr, "granstudy: warning: %s: %s%s\n", file.c_str(), precision_line,
                   coarseness > 0.1 ? " (measured anyway: --force)" : ": z may be off; %.17g is exact");
    if (m.n_bulk < 500)
      std::fprintf(stderr,
                   "granstudy: warning: %s: the bulk holds %lld grains (fewer than 500): z and phi_f carry a large "
                   "sampling error; bulk_bottom and bulk_top (--set) move its limits\n",
                   file.c_str(), static_cast<long long>(m.n_bulk));
    std::printf("file                 %s\n", file.c_str());
    if (is_dump)
      std::printf("precision            x %d, y %d, z %d significant digits (as the values round-trip): %.2g d "
                  "(%.2g of the mean overlap)\n",
                  precision.column_digits[0], precision.column_digits[1], precision.column_digits[2],
                  precision.resolution, coarseness);
    if (sidecar)
      std::printf("parameters           from %s (job %s); bulk from %g d above the bed to %g d below the surface\n",
                  sidecar->path.c_str(), sidecar->job_id.c_str(), p.bulk_bottom, p.bulk_top);
    else
      std::printf("parameters           the defaults and --set; bulk from %g d above the bed to %g d below the surface "
                  "(a job's own come with `granstudy export JOB --out F`)\n",
                  p.bulk_bottom, p.bulk_top);
    std::printf("grains               %zu mobile, %zu bed, box %g x %g\n", sim.state().n_mobile, sim.state().n_bed(),
                sim.state().Lx, sim.state().Ly);
    print_packing(m);
    if (!json_out.empty()) {
      nlohmann::json j;
      j["file"] = file;
      j["params"] = params_to_json(p);
      j["measurements"] = measurements_to_json(m);
      if (is_dump)
        j["precision"] = {{"significant_digits", precision.significant_digits},
                          {"column_digits", precision.column_digits},
                          {"resolution", precision.resolution},
                          {"over_mean_overlap", coarseness}};
      if (sidecar) j["parameters_from"] = sidecar->path;
      common::write_atomically(json_out, j.dump(1) + "\n");
    }
    return 0;
  } catch (const std::exception& e) {
    return report_error(e);
  }
}

int cmd_params(int argc, char** argv) {
  try {
    Args a(argc, argv, 2);
    if (a.flag("help")) return show_help("params");
    const bool as_json = a.flag("json");
    a.finish();
    if (as_json) {
      std::printf("%s\n", params_to_json(SimParams{}).dump(1).c_str());
      return 0;
    }
    std::printf("%-15s %-7s %-12s %s\n", "key", "type", "default", "meaning");
    for (const auto& info : param_table()) {
      // A long default (a rule, not a value) goes into the meaning.
      const bool short_default = info.default_text.size() <= 12;
      std::printf("%-15s %-7s %-12s %s%s\n", std::string(info.name).c_str(), std::string(info.type).c_str(),
                  short_default ? info.default_text.c_str() : "(see text)", std::string(info.help).c_str(),
                  short_default ? "" : (" (default: " + info.default_text + ")").c_str());
    }
    return 0;
  } catch (const std::exception& e) {
    return report_error(e);
  }
}

}  // namespace granstudy::cli
