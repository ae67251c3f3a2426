// Figure fits on synthetic data with known parameters, and every figure
// query against a small hand-made database with hand-computed answers.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "db/database.hpp"
#include "figures/figures.hpp"
#include "figures/fit.hpp"
#include "engine/rng.hpp"

namespace granstudy::figures {
namespace {

// Gaussian noise from the engine's deterministic generator (Box-Muller).
double gauss(Rng& r) { return std::sqrt(-2 * std::log(1 - r.uniform())) * std::cos(2 * M_PI * r.uniform()); }

TEST(Fits, PowerLawRecoversAlphaWithinItsError) {
  Rng rng(3);
  std::vector<double> x, y;
  for (int i = 0; i < 25; ++i) {
    const double h = std::pow(10.0, -4 + 2.0 * i / 24);
    x.push_back(h);
    y.push_back(0.8 * std::pow(h, -0.52) * (1 + 0.03 * gauss(rng)));
  }
  const Fit f = fit_power_law(x, y);
  EXPECT_NEAR(f.value[0], 0.52, 4 * f.error[0]);
  EXPECT_NEAR(f.value[1], 0.8, 4 * f.error[1]);
  EXPECT_GT(f.error[0], 1e-4);  // the noise shows in the error
  EXPECT_LT(f.error[0], 0.02);
  // Exact data: exact answer.
  for (std::size_t i = 0; i < x.size(); ++i) y[i] = 2.0 * std::pow(x[i], -0.5);
  const Fit e = fit_power_law(x, y);
  EXPECT_NEAR(e.value[0], 0.5, 1e-12);
  EXPECT_NEAR(e.value[1], 2.0, 1e-11);
}

TEST(Fits, HardSphereApproachRecoversZInfinityAndExponent) {
  // z = 6.01 + 60 k^-0.498 on the paper's k_n range, with 0.002 noise.
  Rng rng(5);
  std::vector<double> k, z, s;
  for (double kn : {2e5, 6.3e5, 2e6, 6.3e6, 2e7, 6.3e7, 2e8, 2e9}) {
    k.push_back(kn);
    z.push_back(6.01 + 60.0 * std::pow(kn, -0.498) + 0.002 * gauss(rng));
    s.push_back(0.002);
  }
  const Fit f = fit_hard_sphere_approach(k, z, s);
  ASSERT_TRUE(f.converged);
  EXPECT_NEAR(f.value[0], 6.01, 4 * f.error[0] + 1e-3);
  EXPECT_NEAR(f.value[2], 0.498, 4 * f.error[2] + 1e-3);
  EXPECT_LT(f.error[0], 0.05);
  // A slower, frictional approach: z = 4.5 + 3 k^-0.25.
  std::vector<double> zf;
  for (double kn : k) zf.push_back(4.5 + 3.0 * std::pow(kn, -0.25));
  const Fit g = fit_hard_sphere_approach(k, zf);
  EXPECT_NEAR(g.value[0], 4.5, 1e-6);
  EXPECT_NEAR(g.value[2], 0.25, 1e-6);
}

TEST(Fits, ExponentIntervalIsTheBruteForceProfile) {
  // Figure 7's frictionless points (N = 2000, four seeds): the interval where
  // the profile chi^2 of the exponent is within 1 of its minimum, against an
  // independent brute force: chi^2 on a (z_inf, alpha) grid with a at its
  // best, minimized over z_inf for each alpha.
  const std::vector<double> k{2e5, 6.3246e5, 2e6, 6.3246e6, 2e7, 6.3246e7};
  const std::vector<double> z{6.1209, 6.0670, 6.0517, 6.0377, 6.0341, 6.0265};
  const std::vector<double> s{0.0061, 0.0070, 0.0115, 0.0100, 0.0117, 0.0107};
  const ExponentInterval r = hard_sphere_exponent_interval(k, z, s);
  ASSERT_TRUE(r.bounded_lo && r.bounded_hi);
  double best = 1e300, lo = 10, hi = 0;
  std::vector<std::pair<double, double>> profile;
  for (int ia = 1; ia <= 400; ++ia) {
    const double al = 0.005 * ia;
    double m = 1e300;
    for (int iz = 0; iz <= 2000; ++iz) m = std::min(m, hard_sphere_chi2(k, z, s, 5.95 + 0.0001 * iz, al));
    profile.emplace_back(al, m);
    best = std::min(best, m);
  }
  for (const auto& [al, m] : profile)
    if (m <= best + 1.0) {
      lo = std::min(lo, al);
      hi = std::max(hi, al);
    }
  EXPECT_NEAR(r.chi2_min, best, 1e-3);
  EXPECT_NEAR(r.lo, lo, 0.006);
  EXPECT_NEAR(r.hi, hi, 0.006);
  EXPECT_LT(r.lo, r.best);
  EXPECT_GT(r.hi, r.best);
  // The best exponent is the full three-parameter fit's.
  const Fit f = fit_hard_sphere_approach(k, z, s);
  EXPECT_NEAR(r.best, f.value[2], 2e-3);
  EXPECT_NEAR(r.chi2_min, f.chi2, 1e-4);
}

TEST(Fits, FixedExponentFitIsTheStraightLineInKToTheMinusAlpha) {
  // Points on z = 4.8 + 3 k^-1/4 give the line back with chi^2 = 0; the error
  // of z_inf is the textbook one of a straight line through equally weighted
  // points, sigma sqrt(sum x^2 / (n sum x^2 - (sum x)^2)), x = k^-1/4.
  const std::vector<double> k{2e5, 6.3246e5, 2e6, 6.3246e6, 2e7};
  std::vector<double> z, s(k.size(), 0.02);
  double sx = 0, sxx = 0;
  for (double kk : k) {
    const double x = std::pow(kk, -0.25);
    z.push_back(4.8 + 3.0 * x);
    sx += x;
    sxx += x * x;
  }
  const FixedExponentFit f = fit_hard_sphere_fixed_exponent(k, z, s, 0.25);
  EXPECT_NEAR(f.z_inf, 4.8, 1e-12);
  EXPECT_NEAR(f.a, 3.0, 1e-9);
  EXPECT_NEAR(f.chi2, 0.0, 1e-18);
  const double n = static_cast<double>(k.size());
  EXPECT_NEAR(f.z_inf_err, 0.02 * std::sqrt(sxx / (n * sxx - sx * sx)), 1e-12);
  EXPECT_NEAR(f.a_err, 0.02 * std::sqrt(n / (n * sxx - sx * sx)), 1e-9);
  // Its chi^2 is the profile's at that exponent, and its z_inf the profile's.
  z[1] += 0.01;
  double zi = 0;
  const double c = hard_sphere_profile_chi2(k, z, s, 0.25, &zi);
  const FixedExponentFit g = fit_hard_sphere_fixed_exponent(k, z, s, 0.25);
  EXPECT_DOUBLE_EQ(g.chi2, c);
  EXPECT_DOUBLE_EQ(g.z_inf, zi);
  EXPECT_GT(g.chi2, 0.1);
}

TEST(Fits, PooledSeedErrorsAreThePooledVarianceOfTheRawSeeds) {
  // Three points with 4, 8 and 4 seeds. The reference pools the raw
  // deviations from each point's mean: s^2 = sum (z - mean)^2 / sum (n - 1);
  // each point's error is then s / sqrt(n).
  const std::vector<std::vector<double>> raw{
      {6.10, 6.13, 6.12, 6.09}, {6.05, 6.07, 6.02, 6.06, 6.08, 6.04, 6.05, 6.03}, {6.03, 6.04, 6.06, 6.01}};
  std::vector<double> stderr_, seeds;
  double ss = 0, dof = 0;
  for (const auto& r : raw) {
    const double n = static_cast<double>(r.size());
    double mean = 0;
    for (double z : r) mean += z / n;
    double dev2 = 0;
    for (double z : r) dev2 += (z - mean) * (z - mean);
    ss += dev2;
    dof += n - 1;
    stderr_.push_back(std::sqrt(dev2 / (n - 1) / n));
    seeds.push_back(n);
  }
  const std::vector<double> e = pooled_seed_errors(stderr_, seeds);
  ASSERT_EQ(e.size(), raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) EXPECT_NEAR(e[i], std::sqrt(ss / dof / seeds[i]), 1e-12) << i;
  EXPECT_LT(e[1], e[0]);  // the point with more seeds weighs more
  // Equal seed counts: the root mean square of the errors, as before mixed counts.
  const std::vector<double> same = pooled_seed_errors({0.01, 0.02, 0.0}, {4, 4, 4});
  for (double x : same) EXPECT_NEAR(x, std::sqrt((0.01 * 0.01 + 0.02 * 0.02) / 2), 1e-15);
  // One seed everywhere: nothing to pool.
  for (double x : pooled_seed_errors({0.0, 0.0}, {1, 1})) EXPECT_EQ(x, 0.0);
}

TEST(Fits, ExponentIntervalOfAFlatSeriesIsNotBoundedAbove) {
  // Points that do not fall with k: any fast enough decay fits them.
  const std::vector<double> k{2e5, 6.3e5, 2e6, 6.3e6, 2e7};
  const std::vector<double> z{4.90, 4.91, 4.89, 4.90, 4.91};
  const std::vector<double> s(5, 0.01);
  const ExponentInterval r = hard_sphere_exponent_interval(k, z, s);
  EXPECT_FALSE(r.bounded_hi);
  EXPECT_DOUBLE_EQ(r.hi, 5.0);
}

TEST(Fits, ExponentialDecayRecoversThePapersCurve) {
  Rng rng(7);
  std::vector<double> x, y, s;
  for (double phi : {0.02, 0.05, 0.08, 0.1, 0.13, 0.16, 0.2, 0.25, 0.3}) {
    x.push_back(phi);
    y.push_back(0.5778 + 0.0567 * std::exp(-4.3 * phi) + 0.0005 * gauss(rng));
    s.push_back(0.0005);
  }
  const Fit f = fit_exp_decay(x, y, s);
  ASSERT_TRUE(f.converged);
  EXPECT_NEAR(f.value[0], 0.5778, 4 * f.error[0]);
  EXPECT_NEAR(f.value[1], 0.0567, 4 * f.error[1]);
  EXPECT_NEAR(f.value[2], 4.3, 4 * f.error[2]);
  EXPECT_LT(f.error[2], 2.0);
}

// A database with two seeds per parameter set, values chosen by hand.
class Queries : public ::testing::Test {
 protected:
  void SetUp() override {
    path = (std::filesystem::temp_directory_path() / ("granstudy_queries_" + std::to_string(::getpid()) + ".db")).string();
    for (const char* s : {"", "-wal", "-shm"}) std::filesystem::remove(path + s);
    d = std::make_unique<db::Database>(path, db::OpenMode::read_write);
    d->exec("INSERT INTO studies(study_id, name, spec_json, created_at, updated_at) VALUES "
            "(1, 'fig2', '{}', 'now', 'now'), (2, 'fig7', '{}', 'now', 'now'), (3, 'fig9', '{}', 'now', 'now'), "
            "(4, 'accuracy', '{}', 'now', 'now'), (5, 'other', '{}', 'now', 'now')");
    // fig2: (eps, mu) = (0.88, 0) z 6.1 and 6.2; (0.88, 0.5) z 4.8 and 5.0; (0.26, 0.5) one seed z 4.7.
    job("a", 1, 0.88, 0.0, 2e5, 0.13, 0.05, 0.1, 1000, 6.1, 0.640);
    job("b", 1, 0.88, 0.0, 2e5, 0.13, 0.05, 0.1, 1000, 6.2, 0.636);
    job("c", 1, 0.88, 0.5, 2e5, 0.13, 0.05, 0.1, 1000, 4.8, 0.610);
    job("d", 1, 0.88, 0.5, 2e5, 0.13, 0.05, 0.1, 1000, 5.0, 0.606);
    job("e", 1, 0.26, 0.5, 2e5, 0.13, 0.05, 0.1, 1000, 4.7, 0.600);
    job("x", 5, 0.88, 0.5, 2e5, 0.13, 0.05, 0.1, 1000, 9.9, 0.999);  // another study: must not count
    // fig7: mu = 0, k_n = 2e6: z 6.05 and 6.07.
    job("f", 2, 0.88, 0.0, 2e6, 0.13, 0.05, 0.1, 1000, 6.05, 0.64);
    job("g", 2, 0.88, 0.0, 2e6, 0.13, 0.05, 0.1, 1000, 6.07, 0.64);
    // and one of another phi_i (figure 9's, as rev2_fig7_fig9 holds them): not a point of figure 7.
    job("y", 2, 0.88, 0.0, 2e6, 0.3, 0.05, 0.1, 1000, 9.0, 0.64);
    // fig9: phi_i = 0.02: phi_f 0.63 and 0.62.
    job("h", 3, 0.88, 0.5, 2e5, 0.02, 0.05, 0.1, 1000, 5.1, 0.63);
    job("i", 3, 0.88, 0.5, 2e5, 0.02, 0.05, 0.1, 1000, 5.3, 0.62);
    // accuracy, seeds 1 and 2: finest dt 0.01 (z 5.0, 5.2), dt 0.1 (z 4.8, 4.8), skin 0.3 at dt 0.05 (z 5.3,
    // 5.6), and a seed 3 of skin 0.3 that the finest lacks (z 9.0: no pair, not read).
    job("j", 4, 0.88, 0.5, 2e5, 0.3, 0.01, 0.1, 1000, 5.0, 0.60, 50, 1);
    job("k", 4, 0.88, 0.5, 2e5, 0.3, 0.01, 0.1, 1000, 5.2, 0.62, 70, 2);
    job("l", 4, 0.88, 0.5, 2e5, 0.3, 0.10, 0.1, 1000, 4.8, 0.59, 5, 1);
    job("m", 4, 0.88, 0.5, 2e5, 0.3, 0.10, 0.1, 1000, 4.8, 0.59, 7, 2);
    job("n", 4, 0.88, 0.5, 2e5, 0.3, 0.05, 0.3, 1000, 5.3, 0.61, 9, 1);
    job("o", 4, 0.88, 0.5, 2e5, 0.3, 0.05, 0.3, 1000, 5.6, 0.61, 11, 2);
    job("p", 4, 0.88, 0.5, 2e5, 0.3, 0.05, 0.3, 1000, 9.0, 0.61, 11, 3);
    // Distributions for (0.88, 0.5): P_z bin 4: 0.3 and 0.5; zeta bins 0, 1: (0.2, 0.4) and (0.4, 0.4).
    dist("c", "P_z", 4, 3.5, 4.5, 0.3);
    dist("d", "P_z", 4, 3.5, 4.5, 0.5);
    dist("c", "zeta", 0, 0.0, 0.02, 0.2);
    dist("d", "zeta", 0, 0.0, 0.02, 0.4);
    dist("c", "zeta", 1, 0.02, 0.04, 0.4);
    dist("d", "zeta", 1, 0.02, 0.04, 0.4);
    dist("c", "g_r", 100, 1.0, 1.01, 8.0);
    dist("d", "g_r", 100, 1.0, 1.01, 6.0);
    dist("c", "g_near_contact", 10, 1e-4, 1.2589e-4, 30.0);
    dist("d", "g_near_contact", 10, 1e-4, 1.2589e-4, 50.0);
  }
  void TearDown() override {
    d.reset();
    for (const char* s : {"", "-wal", "-shm"}) std::filesystem::remove(path + s);
  }
  void job(const std::string& id, int study, double eps, double mu, double kn, double phi_i, double dt, double skin,
           int check, double z, double phi, double wall = 1.0, int seed = 0) {
    char sql[1024];
    const std::string seed_sql = seed > 0 ? std::to_string(seed) : "NULL";  // (0: no seed stored)
    std::snprintf(sql, sizeof sql,
                  "INSERT INTO jobs(job_id, params_json, eps, mu, kn, phi_i, dt_factor, skin, ke_check_every, seed, "
                  "state, created_at) VALUES ('%s', '{}', %.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %d, %s, 'done', 'now');"
                  "INSERT INTO study_jobs VALUES (%d, '%s');"
                  "INSERT INTO results(job_id, coordination_number, phi_final, n_bulk, surface_height, wall_s, steps, "
                  "mean_overlap) VALUES ('%s', %.17g, %.17g, 100, 50, %.17g, 1000, 1e-5);",
                  id.c_str(), eps, mu, kn, phi_i, dt, skin, check, seed_sql.c_str(), study, id.c_str(), id.c_str(), z,
                  phi, wall);
    d->exec(sql);
  }
  void dist(const std::string& id, const char* kind, int bin, double lo, double hi, double v) {
    char sql[512];
    std::snprintf(sql, sizeof sql, "INSERT INTO distributions VALUES ('%s', '%s', %d, %.17g, %.17g, %.17g)", id.c_str(),
                  kind, bin, lo, hi, v);
    d->exec(sql);
  }
  // Run a figure query with :study bound; rows as column -> value.
  std::vector<std::map<std::string, double>> q(const std::string& name, const std::string& study) {
    db::Stmt st = d->prepare(query_text(name));
    st.bind_named(":study", study);
    std::vector<std::map<std::string, double>> rows;
    while (st.step()) {
      std::map<std::string, double> r;
      for (int c = 0; c < st.columns(); ++c) r[st.name(c)] = st.is_null(c) ? NAN : st.real(c);
      rows.push_back(r);
    }
    return rows;
  }
  std::string path;
  std::unique_ptr<db::Database> d;
};

// stderr of two values a, b: |a - b| / 2.
TEST_F(Queries, Fig2And3MeansAndStandardErrorsOverSeeds) {
  const auto z = q("fig2", "fig2");
  ASSERT_EQ(z.size(), 3u);  // (0.88, 0), (0.88, 0.5), (0.26, 0.5): eps descending, then mu
  EXPECT_EQ(z[0].at("eps"), 0.88);
  EXPECT_EQ(z[0].at("mu"), 0.0);
  EXPECT_NEAR(z[0].at("z"), 6.15, 1e-12);
  EXPECT_NEAR(z[0].at("z_stderr"), 0.05, 1e-9);
  EXPECT_NEAR(z[1].at("z"), 4.9, 1e-12);
  EXPECT_NEAR(z[1].at("z_stderr"), 0.1, 1e-9);
  EXPECT_EQ(z[1].at("seeds"), 2);
  EXPECT_TRUE(std::isnan(z[2].at("z_stderr")));  // one seed: no spread
  EXPECT_NEAR(z[2].at("z"), 4.7, 1e-12);
  const auto phi = q("fig3", "fig2");
  EXPECT_NEAR(phi[0].at("phi_f"), 0.638, 1e-12);
  EXPECT_NEAR(phi[0].at("phi_f_stderr"), 0.002, 1e-9);
  // The same query over another study sees only its jobs.
  const auto other = q("fig2", "other");
  ASSERT_EQ(other.size(), 1u);
  EXPECT_NEAR(other[0].at("z"), 9.9, 1e-12);
  // A comma list (--study fig2,other) sees the union; a name is matched whole
  // ("oth" is no study, though "other" begins with it).
  const auto both = q("fig2", "fig2,other");
  ASSERT_EQ(both.size(), 3u);
  EXPECT_EQ(both[1].at("seeds"), 3);
  EXPECT_NEAR(both[1].at("z"), (4.8 + 5.0 + 9.9) / 3, 1e-12);
  const auto prefix = q("fig2", "fig2,oth");
  ASSERT_EQ(prefix.size(), 3u);
  EXPECT_EQ(prefix[1].at("seeds"), 2);
}

TEST_F(Queries, DistributionFigures) {
  const auto pz = q("fig4", "fig2");
  ASSERT_EQ(pz.size(), 1u);
  EXPECT_EQ(pz[0].at("contacts"), 4);
  EXPECT_NEAR(pz[0].at("P"), 0.4, 1e-12);
  EXPECT_NEAR(pz[0].at("P_stderr"), 0.1, 1e-9);
  const auto gr = q("fig5", "fig2");
  ASSERT_EQ(gr.size(), 1u);
  EXPECT_NEAR(gr[0].at("r"), 1.005, 1e-12);
  EXPECT_NEAR(gr[0].at("g"), 7.0, 1e-12);
  const auto near = q("fig6", "fig2");
  ASSERT_EQ(near.size(), 1u);
  EXPECT_NEAR(near[0].at("h"), std::sqrt(1e-4 * 1.2589e-4), 1e-15);
  EXPECT_NEAR(near[0].at("g"), 40.0, 1e-12);
  EXPECT_NEAR(near[0].at("g_stderr"), 10.0, 1e-9);
  // zeta: bin means 0.3 and 0.4, normalized by the max 0.4.
  const auto zeta = q("fig8", "fig2");
  ASSERT_EQ(zeta.size(), 2u);
  EXPECT_NEAR(zeta[0].at("p"), 0.3, 1e-12);
  EXPECT_NEAR(zeta[0].at("p_over_max"), 0.75, 1e-12);
  EXPECT_NEAR(zeta[1].at("p_over_max"), 1.0, 1e-12);
  // and their errors over the two seeds: (0.2, 0.4) gives 0.1, (0.4, 0.4) none.
  EXPECT_NEAR(zeta[0].at("p_stderr"), 0.1, 1e-9);
  EXPECT_NEAR(zeta[0].at("p_over_max_stderr"), 0.25, 1e-9);
  EXPECT_NEAR(zeta[1].at("p_stderr"), 0.0, 1e-9);
}

TEST_F(Queries, Fig7Fig9AndAccuracy) {
  const auto k = q("fig7", "fig7");
  ASSERT_EQ(k.size(), 1u);
  EXPECT_EQ(k[0].at("kn"), 2e6);
  EXPECT_EQ(k[0].at("seeds"), 2);  // the phi_i = 0.3 job left out: figure 7 is at one phi_i
  EXPECT_EQ(k[0].at("phi_i"), 0.13);
  EXPECT_NEAR(k[0].at("z"), 6.06, 1e-12);
  EXPECT_NEAR(k[0].at("z_stderr"), 0.01, 1e-9);
  const auto p = q("fig9", "fig9");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NEAR(p[0].at("phi_f"), 0.625, 1e-12);
  EXPECT_NEAR(p[0].at("phi_f_stderr"), 0.005, 1e-9);
  const auto a = q("accuracy", "accuracy");
  ASSERT_EQ(a.size(), 3u);  // ordered by skin, check cadence, dt: (0.1: dt 0.01, 0.1), (0.3: dt 0.05)
  EXPECT_EQ(a[0].at("dt_factor"), 0.01);
  EXPECT_NEAR(a[0].at("dz"), 0.0, 1e-12);
  EXPECT_NEAR(a[0].at("wall_s"), 60.0, 1e-12);
  EXPECT_EQ(a[1].at("dt_factor"), 0.1);
  EXPECT_NEAR(a[1].at("dz"), 4.8 - 5.1, 1e-12);
  EXPECT_NEAR(a[1].at("dz_stderr"), 0.1, 1e-9);  // differences -0.2 and -0.4
  EXPECT_NEAR(a[1].at("dphi_f"), 0.59 - 0.61, 1e-12);
  EXPECT_EQ(a[2].at("skin"), 0.3);
  EXPECT_EQ(a[2].at("seeds"), 2);  // seed 3 has no finest seed 3
  EXPECT_NEAR(a[2].at("dz"), 0.35, 1e-12);
  // Paired: the differences 0.3 and 0.4 (unpaired, the two settings' spreads would give 0.18).
  EXPECT_NEAR(a[2].at("dz_stderr"), 0.05, 1e-9);
}

}  // namespace
}  // namespace granstudy::figures
