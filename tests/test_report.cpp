// The report's statistics against tabulated values, its SVG plotter's
// determinism and escaping, and its speed-against-error table on known
// answers (the end-to-end checks are tests/report_*.sh).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <limits>

#include "report/accuracy.hpp"
#include "report/analysis.hpp"
#include "report/data.hpp"
#include "report/stats.hpp"
#include "report/svg.hpp"

using namespace granstudy::report;

TEST(ReportStats, ChiSquareSurvivalMatchesTables) {
  // 95 % and 99.9 % points of the chi-square distribution (Abramowitz & Stegun, table 26.8).
  EXPECT_NEAR(chi2_survival(3.841459, 1), 0.05, 1e-6);
  EXPECT_NEAR(chi2_survival(5.991465, 2), 0.05, 1e-6);
  EXPECT_NEAR(chi2_survival(7.814728, 3), 0.05, 1e-6);
  EXPECT_NEAR(chi2_survival(18.307038, 10), 0.05, 1e-6);
  EXPECT_NEAR(chi2_survival(29.588298, 10), 0.001, 1e-7);
  EXPECT_NEAR(chi2_survival(0.0157908, 1), 0.9, 1e-6);  // the lower tail's side of the series
  // k = 2: exactly exp(-x/2).
  for (double x : {0.1, 1.0, 4.0, 30.0}) EXPECT_NEAR(chi2_survival(x, 2), std::exp(-x / 2), 1e-12 * (1 + std::exp(-x / 2)));
  EXPECT_EQ(chi2_survival(0.0, 3), 1.0);
  EXPECT_THROW(chi2_survival(1.0, 0), std::invalid_argument);
}

// Student's t and chi-square quantiles against printed tables (Abramowitz &
// Stegun 26.10 and 26.8; NIST/SEMATECH e-Handbook 1.3.6.7.2), fractional
// degrees of freedom between their neighbours.
TEST(ReportStats, QuantilesMatchTables) {
  const std::pair<double, double> t975[] = {{1, 12.706205}, {2, 4.302653}, {3, 3.182446}, {4, 2.776445},
                                            {5, 2.570582}, {10, 2.228139}, {30, 2.042272}, {120, 1.979930}};
  for (const auto& [dof, t] : t975) EXPECT_NEAR(t_quantile(0.975, dof), t, 2e-6) << dof;
  EXPECT_NEAR(t_quantile(0.95, 3), 2.353363, 2e-6);   // the 90 % interval of TOST at 4 seeds
  EXPECT_NEAR(t_quantile(0.975, INFINITY), 1.959964, 2e-6);
  EXPECT_GT(t_quantile(0.975, 2.5), t_quantile(0.975, 3));
  EXPECT_LT(t_quantile(0.975, 2.5), t_quantile(0.975, 2));
  EXPECT_NEAR(t_two_sided_p(2.776445, 4), 0.05, 1e-6);
  EXPECT_NEAR(t_two_sided_p(-12.706205, 1), 0.05, 1e-6);
  EXPECT_NEAR(chi2_quantile(0.95, 44), 60.480887, 1e-5);
  EXPECT_NEAR(chi2_quantile(0.95, 1), 3.841459, 1e-6);
  EXPECT_TRUE(std::isnan(t_quantile(0.975, 0)));
}

// Seed samples and the differences of the policy, by hand.
TEST(ReportStats, SeedSamplesWelchPairedAndAgainstAValue) {
  const SeedSample a = seed_sample({4.80, 4.84, 4.82, 4.86});
  EXPECT_EQ(a.n, 4);
  EXPECT_NEAR(a.mean, 4.83, 1e-12);
  EXPECT_NEAR(a.sd, std::sqrt(0.002 / 3), 1e-12);
  EXPECT_NEAR(a.se, a.sd / 2, 1e-12);
  EXPECT_TRUE(std::isnan(seed_sample({1.0}).se));
  // Welch: unequal variances and sizes; Satterthwaite's dof by the formula.
  const SeedSample b = seed_sample({4.70, 4.90, 4.60, 5.00, 4.75, 4.85});
  const Estimate w = welch_difference(a, b);
  const double va = a.se * a.se, vb = b.se * b.se;
  EXPECT_NEAR(w.value, a.mean - b.mean, 1e-12);
  EXPECT_NEAR(w.se, std::sqrt(va + vb), 1e-12);
  EXPECT_NEAR(w.dof, (va + vb) * (va + vb) / (va * va / 3 + vb * vb / 5), 1e-9);
  EXPECT_GT(w.dof, 3.0);
  EXPECT_LT(w.dof, 8.0);
  // Paired: the scatter common to both sides cancels.
  const Estimate p = paired_difference({4.80, 4.84, 4.82, 4.86}, {4.75, 4.80, 4.76, 4.82});
  EXPECT_NEAR(p.value, 0.0475, 1e-12);
  EXPECT_EQ(p.dof, 3);
  EXPECT_LT(p.se, w.se);
  EXPECT_THROW(paired_difference({1, 2}, {1}), std::invalid_argument);
  // Against a value with its own error: Satterthwaite with the value exact.
  const Estimate v = against_value(a, 4.80, 0.01);
  EXPECT_NEAR(v.value, 0.03, 1e-12);
  EXPECT_NEAR(v.se, std::sqrt(va + 1e-4), 1e-12);
  EXPECT_NEAR(v.dof, (va + 1e-4) * (va + 1e-4) / (va * va / 3), 1e-6);
  const Interval i = t_interval({1.0, 0.1, 4}, 0.95);
  EXPECT_NEAR(i.lo, 1.0 - 0.2776445, 1e-6);
  EXPECT_NEAR(i.hi, 1.0 + 0.2776445, 1e-6);
}

// TOST: equivalent only when the 90 % interval is inside the tolerance,
// different only when the 95 % interval is wholly outside it.
TEST(ReportStats, EquivalenceTestDecidesOnlyWhatTheIntervalsDecide) {
  EXPECT_EQ(equivalence_test({0.001, 0.002, 3}, 0.01), Equivalence::equivalent);
  EXPECT_EQ(equivalence_test({0.001, 0.004, 3}, 0.01), Equivalence::undecided);   // 90 %: ±0.0094 + 0.001
  EXPECT_EQ(equivalence_test({0.05, 0.004, 3}, 0.01), Equivalence::different);    // 95 %: 0.037 .. 0.063
  EXPECT_EQ(equivalence_test({-0.05, 0.004, 3}, 0.01), Equivalence::different);
  EXPECT_EQ(equivalence_test({0.02, 0.004, 3}, 0.01), Equivalence::undecided);    // 95 % reaches 0.0073
  // One degree of freedom (two seeds): an interval this wide decides nothing.
  EXPECT_EQ(equivalence_test({0.0, 0.003, 1}, 0.01), Equivalence::undecided);
  EXPECT_EQ(equivalence_test({0.0, NAN, 3}, 0.01), Equivalence::undecided);
  EXPECT_EQ(equivalence_test({0.0, 0.001, 3}, 0), Equivalence::undecided);
}

TEST(ReportStats, NormalAndDifferences) {
  EXPECT_NEAR(normal_two_sided_p(1.959964), 0.05, 1e-6);
  EXPECT_NEAR(normal_two_sided_p(-1.959964), 0.05, 1e-6);
  EXPECT_NEAR(sigmas_apart(6.140, 0.004, 6.144, 0.002), -0.004 / std::sqrt(2e-5), 1e-12);
  EXPECT_TRUE(std::isnan(sigmas_apart(1, 0, 2, 0)));
}

TEST(ReportStats, JointTestUsesTheCovariance) {
  // Uncorrelated: the sum of the squared deviations in sigmas.
  EXPECT_NEAR(joint_chi2({1.0, 2.0}, {0.01, 0, 0, 0.04}, {1.1, 2.2}, {0, 0}), 1.0 + 1.0, 1e-12);
  // Strongly correlated errors, deviations along the correlation: far less
  // surprising than one parameter at a time says (1 + 1 = 2).
  const double r = 0.99;
  const double along = joint_chi2({1.1, 2.2}, {0.01, r * 0.02, r * 0.02, 0.04}, {1.0, 2.0}, {0, 0});
  EXPECT_NEAR(along, 2.0 / (1 + r), 1e-9);
  // ... and across it, far more.
  const double across = joint_chi2({1.1, 1.8}, {0.01, r * 0.02, r * 0.02, 0.04}, {1.0, 2.0}, {0, 0});
  EXPECT_NEAR(across, 2.0 / (1 - r), 1e-6);
  // The paper's errors add to ours.
  EXPECT_NEAR(joint_chi2({1.0}, {0.01}, {1.2}, {std::sqrt(0.03)}), 1.0, 1e-12);
}

TEST(ReportSvg, SameInputSameBytesAndTextEscaped) {
  SvgPlot p;
  p.title = "z < 6 & \"so\"";
  p.logx = true;
  p.series.push_back({"ours", {{2e5, 6.14, 0.004}, {6.3e5, 6.08, 0.002}, {2e6, 6.05, std::nan("")}}, false, false, 1, 0});
  p.series.push_back({"curve", {{2e5, 6.1, 0}, {2e6, 6.0, 0}}, true, true, 0, 0});
  const std::string a = render_svg(p), b = render_svg(p);
  EXPECT_EQ(a, b);
  EXPECT_NE(a.find("z &lt; 6 &amp; &quot;so&quot;"), std::string::npos);
  EXPECT_EQ(a.find("z < 6"), std::string::npos);
  EXPECT_EQ(a.rfind("<svg", 0), 0u);
  EXPECT_NE(a.find("stroke-dasharray"), std::string::npos);
  // Three markers (circles) and one error bar fewer than points: the NaN one has none.
  std::size_t circles = 0;
  for (std::size_t at = a.find("<circle"); at != std::string::npos; at = a.find("<circle", at + 1)) ++circles;
  EXPECT_EQ(circles, 3u + 1u);  // the three points and the legend's marker
}

// Speed against error (report/accuracy.hpp) on made-up jobs whose answer is
// known: every time step within the tolerances of the finest but dt_factor
// 0.2, whose z is 0.08 off; a seventh seed at 0.2 that agrees with the finest
// (shown, never counted: rule b), a skin whose seed 3 stalled and was replaced
// by seed 7 (no longer the finest's seeds: Welch's difference, not a crash),
// and a skin short of its seeds.
namespace {
// One made-up done job of the accuracy scene with one knob set; z and φᶠ the
// seed's (0.01 and 0.0005 a seed) plus the setting's offset and a pair noise.
struct AccuracyJobs {
  Data d;
  int id = 0;
  void add(const std::string& knob, double value, int seed, double dz, double dphi, double wall_s,
           std::int64_t steps) {
    Job j;
    char name[32];
    std::snprintf(name, sizeof name, "job%04d", id++);
    j.job_id = name;
    j.studies = {"rev2_accuracy"};
    j.params = scene({{"mu", 0.5}, {"eps", 0.88}, {"kn", 2e5}, {"ke_stop", 1e-8}, {"skin", 0.1},
                      {"ke_check_every", 1000}, {"seed", seed}});
    j.params[knob] = knob == "ke_check_every" ? Where(static_cast<std::int64_t>(value)) : Where(value);
    // The seeds scatter by 0.01 in z and 0.0005 in φᶠ; a setting's difference from the finest is
    // its offset and a pair noise of ±0.002 (±0.0001), alternating with the seed.
    const double sign = seed % 2 == 0 ? 1.0 : -1.0;
    j.coordination_number = 4.9 + 0.01 * seed + dz + (dz == 0 ? 0 : 0.002 * sign);
    j.phi_final = 0.61 + 0.0005 * seed + dphi + (dphi == 0 ? 0 : 0.0001 * sign);
    j.wall_s = wall_s, j.steps = steps;
    j.n_mobile = 5000, j.box_x = 10, j.box_y = 10, j.surface_height = 42;
    d.jobs.push_back(j);
  }
};
}  // namespace

TEST(ReportAccuracy, TheCoarsestEqualTimeStepItsGainAndOnlyThePlannedSeeds) {
  AccuracyJobs made;
  Data& d = made.d;
  const auto add = [&](const std::string& knob, double value, int seed, double dz, double dphi, double wall_s,
                       std::int64_t steps) { made.add(knob, value, seed, dz, dphi, wall_s, steps); };
  for (int seed = 1; seed <= 6; ++seed) {
    add("dt_factor", 0.01, seed, 0, 0, 1000, 3'000'000);
    add("dt_factor", 0.02, seed, 0.001, 0.00005, 500, 1'500'000);
    add("dt_factor", 0.05, seed, 0.003, 0.0001, 200, 600'000);
    add("dt_factor", 0.1, seed, 0.005, 0.0002, 125, 300'000);
    add("dt_factor", 0.2, seed, 0.08, 0.0002, 60, 150'000);
  }
  add("dt_factor", 0.2, 7, 0.0001, 0.0001, 60, 150'000);
  for (int seed = 1; seed <= 4; ++seed) add("skin", 0.3, seed, 0.001, 0.0001, 210, 600'000);
  // skin 0.05: seed 3 stalled, replaced by seed 7 (rule b): its seeds are not the finest's, so Welch's.
  for (int seed : {1, 2, 4, 5, 6, 7}) add("skin", 0.05, seed, 0.001, 0.0001, 230, 640'000);
  StalledJob stalled;
  stalled.job_id = "stalled3";
  stalled.params = d.jobs.back().params;
  stalled.params["seed"] = 3;
  d.stalled.push_back(stalled);
  for (auto& j : d.jobs)
    if (j.params.value("skin", 0.0) == 0.05) j.stalled_seeds = {3};

  const AccuracyStudy a = speed_against_error(d);
  ASSERT_EQ(a.finest_seeds, 6);
  EXPECT_DOUBLE_EQ(a.finest_steps, 3e6);
  const auto at = [&](const std::string& label) {
    for (const auto& s : a.settings)
      if (s.label == label) return s;
    ADD_FAILURE() << "no setting " << label;
    return AccuracySetting{};
  };
  EXPECT_EQ(at("dt_factor 0.1").z_equal, Equivalence::equivalent);
  EXPECT_EQ(at("dt_factor 0.1").phi_equal, Equivalence::equivalent);
  EXPECT_NEAR(at("dt_factor 0.1").dz.value, 0.005, 1e-12);
  EXPECT_EQ(at("dt_factor 0.2").seeds, 6);  // the seventh is not counted
  EXPECT_EQ(at("dt_factor 0.2").z_equal, Equivalence::different);
  EXPECT_TRUE(at("dt_factor 0.1").paired);
  EXPECT_TRUE(at("skin 0.05").complete);
  EXPECT_FALSE(at("skin 0.05").paired);
  // Unpaired, the seeds' own scatter (0.01 a seed) enters: ±0.023 at 90 %, wider than the tolerance.
  EXPECT_EQ(at("skin 0.05").z_equal, Equivalence::undecided);
  EXPECT_FALSE(at("skin 0.3").complete);
  EXPECT_EQ(at("skin 0.3").seeds, 0);  // a point short of its seeds is not read

  const std::string text = accuracy_section(a);
  EXPECT_NE(text.find("dt_factor 0.1**: a job takes 10.00 times fewer steps than at 0.01 (8.00 times less wall time, as the jobs ran)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("| dt_factor 0.2 | 6 | 0.080 "), std::string::npos) << text;
  EXPECT_NE(text.find("| skin 0.3 | 0 | short of its seeds"), std::string::npos) << text;
  EXPECT_NE(text.find("| skin 0.05 (Welch: a stalled seed replaced) | 6 | "), std::string::npos) << text;
  EXPECT_EQ(text.find("So far ("), std::string::npos) << text;  // every time step has its seeds

  const auto figures = accuracy_figures(a);
  ASSERT_EQ(figures.size(), 2u);
  EXPECT_EQ(figures[0].name, "accuracy");
  EXPECT_EQ(figures[1].name, "accuracy_phi");
  EXPECT_NE(figures[1].svg.find("tolerance ±0.001"), std::string::npos);
}

// While the finest setting is short of its planned seeds nothing is judged,
// and what is done so far is shown: each setting's done seeds paired with the
// finest's done ones.
TEST(ReportAccuracy, ShortOfThePlanItShowsThePairsSoFarAndJudgesNothing) {
  AccuracyJobs made;
  for (int seed = 1; seed <= 3; ++seed) made.add("dt_factor", 0.01, seed, 0, 0, 1000, 3'000'000);
  for (int seed = 1; seed <= 6; ++seed) made.add("dt_factor", 0.05, seed, 0.003, 0.0001, 200, 600'000);
  made.add("dt_factor", 0.2, 5, 0.08, 0.0002, 60, 150'000);  // a seed the finest has not done: no pair
  const AccuracyStudy a = speed_against_error(made.d);
  EXPECT_EQ(a.finest_seeds, 0);
  EXPECT_EQ(a.finest_done, 3);
  const std::string text = accuracy_section(a);
  EXPECT_NE(text.find("Not judged yet: the finest setting has 3 of its 6 seeds done"), std::string::npos) << text;
  EXPECT_NE(text.find("| dt_factor 0.05 | 6 | 3 | 0.002 ["), std::string::npos) << text;
  EXPECT_EQ(text.find("| dt_factor 0.2 |"), std::string::npos) << text;
  EXPECT_EQ(text.find("coarsest"), std::string::npos) << text;
  EXPECT_TRUE(accuracy_figures(a).empty());
}

// With the finest done but a coarser time step short of its seeds, the
// coarsest equal one is said to be so far (the one still running may be it).
TEST(ReportAccuracy, ACoarserTimeStepShortOfItsSeedsMakesTheVerdictSoFar) {
  AccuracyJobs made;
  for (int seed = 1; seed <= 6; ++seed) {
    made.add("dt_factor", 0.01, seed, 0, 0, 1000, 3'000'000);
    made.add("dt_factor", 0.05, seed, 0.003, 0.0001, 200, 600'000);
  }
  const std::string text = accuracy_section(speed_against_error(made.d));
  EXPECT_NE(text.find("So far (1 of the 4 coarser time steps have their seeds): **The coarsest time step whose z and "
                      "φᶠ equal the finest's: dt_factor 0.05**"),
            std::string::npos)
      << text;
}


// The paper's scale reads its piles under the stall rule of 300 √(d/g) (rule b,
// data.hpp at_scale): a pile done under 100 is the same job; one stalled under
// 100 counts only through its continuation at 300, and the point waits for that;
// one stalled at 300 is replaced by the next seed. Today's scale is untouched.
namespace {
Job paper_pile(int seed, double stall_time, double z, const std::string& study) {
  Job j;
  j.job_id = "s" + std::to_string(seed) + "t" + std::to_string(static_cast<int>(stall_time));
  j.studies = {study};
  j.params = scene({{"mu", 0.0}, {"eps", 0.26}, {"kn", 2e5}, {"ke_stop", 1e-8}, {"seed", seed}});
  j.params["N"] = 20000, j.params["Lx"] = 20.0, j.params["Ly"] = 20.0, j.params["stall_time"] = stall_time;
  j.coordination_number = z;
  j.n_mobile = 20000, j.box_x = 20, j.box_y = 20, j.surface_height = 41;
  return j;
}
StalledJob stalled_pile(int seed, double stall_time) {
  const Job j = paper_pile(seed, stall_time, 0, "paper_fig2");
  return StalledJob{j.job_id, j.studies, j.params};
}
std::vector<int> counted_seeds(const Data& d) {
  const Data planned = with_planned_seeds(d, 4);
  std::vector<int> seeds;
  for (const Job* j : select(planned, scene({{"mu", 0.0}, {"eps", 0.26}, {"kn", 2e5}, {"ke_stop", 1e-8}})))
    seeds.push_back(j->seed());
  std::sort(seeds.begin(), seeds.end());
  return seeds;
}
}  // namespace

TEST(ReportScales, ThePapersScaleReadsItsPilesUnderTheLongerStallRule) {
  Data all;
  all.jobs.push_back(paper_pile(1, 100, 6.141, "paper_fig2"));            // done under 100: the same job at 300
  all.stalled.push_back(stalled_pile(2, 100));                             // stalled under 100 ...
  all.jobs.push_back(paper_pile(2, 300, 6.1414, "paper_stalled_continued"));  // ... done at 300: seed 2 counts
  all.stalled.push_back(stalled_pile(3, 100));
  all.stalled.push_back(stalled_pile(3, 300));                             // stalled at 300 too: replaced
  all.jobs.push_back(paper_pile(4, 100, 6.140, "paper_fig2"));
  all.stalled.push_back(stalled_pile(5, 100));                             // no continuation yet
  all.jobs.push_back(paper_pile(6, 100, 6.139, "paper_fig2"));
  // Seed 5 has no outcome at 300 yet: the point waits for it (it would be the fourth).
  {
    const Data paper = at_scale(all, 20000, 20.0, 20.0, kPaperScaleStallTime);
    EXPECT_EQ(paper.stalled.size(), 1u);  // seed 3 at 300; the stalls under 100 are no outcome here
    ASSERT_EQ(paper.awaiting.size(), 1u);  // seed 5: seeds 2 and 3 have their outcome at 300
    try {
      counted_seeds(paper);
      ADD_FAILURE() << "a point waiting for seed 5's continuation was judged";
    } catch (const IncompletePointSelected& e) {
      EXPECT_NE(std::string(e.what()).find("seed 5 stalled under a shorter stall rule"), std::string::npos) << e.what();
    }
  }
  all.jobs.push_back(paper_pile(5, 300, 6.137, "paper_stalled_continued"));
  const Data paper = at_scale(all, 20000, 20.0, 20.0, kPaperScaleStallTime);
  EXPECT_EQ(counted_seeds(paper), (std::vector<int>{1, 2, 4, 5}));
  for (const auto& j : paper.jobs) {
    EXPECT_EQ(j.params.at("stall_time").get<double>(), 100.0);  // read as the claims' scene
    EXPECT_EQ(j.params.at("N").get<int>(), 5000);
  }
  // Without the longer rule (as before it) the stalled seeds 2, 3 and 5 are replaced and the continuations
  // are another point: seeds 1, 4 and 6 are done, and the point waits for seed 7.
  const Data plain = at_scale(all, 20000, 20.0, 20.0);
  EXPECT_EQ(plain.stalled.size(), 4u);
  EXPECT_THROW(counted_seeds(plain), IncompletePointSelected);
  all.jobs.push_back(paper_pile(7, 100, 6.138, "paper_fig2"));
  EXPECT_EQ(counted_seeds(at_scale(all, 20000, 20.0, 20.0)), (std::vector<int>{1, 4, 6, 7}));
  // Today's scale is not touched by the paper's rule: a 10 d pile at 300 stays at 300.
  Job today = paper_pile(1, 300, 6.14, "rev2_fig2");
  today.params["N"] = 5000, today.params["Lx"] = 10.0, today.params["Ly"] = 10.0;
  all.jobs.push_back(today);
  EXPECT_EQ(at_scale(all, 5000, 10.0, 10.0).jobs.front().params.at("stall_time").get<double>(), 300.0);
}
