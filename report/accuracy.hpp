// Speed against error (issue 51, item 7; docs/reproduction.md "Speed against
// error"): each setting of the time step, the Verlet skin and the KE-check
// cadence against the finest setting, in the paper's scene
// (studies/rev2_accuracy.json), paired by seed and judged by equivalence, with
// the wall time a job took: the coarsest time step whose z and φᶠ are the
// finest's within the tolerances, and what it saves.
#pragma once

#include <string>
#include <vector>

#include "report/data.hpp"
#include "report/plots.hpp"
#include "report/stats.hpp"

namespace granstudy::report {

struct AccuracySetting {
  std::string knob;          // "dt_factor", "skin", "ke_check_every"
  double value = 0;          // the knob's value
  std::string label;         // "dt_factor 0.1"
  int seeds = 0;             // done among the planned ones (seeds 1 … planned)
  bool complete = false;     // all planned seeds done, here and at the finest
  Estimate dz, dphi;         // the setting minus the finest, paired by seed
  bool paired = true;        // false: their counted seeds differ (a stalled one replaced), Welch's difference
  // So far (every done seed, the plan aside): shown while the plan is short, never judged.
  int done = 0;              // done seeds
  int pairs = 0;             // of them, those whose seed the finest has done too
  Estimate dz_so_far, dphi_so_far;  // paired over those (NaN error with one pair)
  Equivalence z_equal = Equivalence::undecided, phi_equal = Equivalence::undecided;
  double wall_s = 0;         // mean wall seconds a job (all attempts)
  double steps = 0;          // mean time steps a job: the cost free of the machine's load
};

struct AccuracyStudy {
  int planned = 6;
  double z_tolerance = 0.02, phi_tolerance = 0.001;
  double finest_wall_s = 0;  // dt_factor 0.01
  double finest_steps = 0;
  int finest_seeds = 0;      // counted (all planned done, else 0)
  int finest_done = 0;       // done so far
  std::vector<AccuracySetting> settings;  // every setting but the finest, in the study's order
  std::string scale;                      // N, box, pile height, seeds
};

// The settings of studies/rev2_accuracy.json read from the data (done jobs,
// seeds 1 … planned of each point, a stalled seed replaced by the next).
AccuracyStudy speed_against_error(const Data& d);

// The report's section (markdown; `html` escapes the same text).
std::string accuracy_section(const AccuracyStudy& a);
// The figures: each setting's Δz (accuracy.svg) and Δφᶠ (accuracy_phi.svg)
// ± its 90 % interval against its wall time a job, the tolerance band; none
// while no setting has its seeds.
std::vector<ReportFigure> accuracy_figures(const AccuracyStudy& a);

}  // namespace granstudy::report
