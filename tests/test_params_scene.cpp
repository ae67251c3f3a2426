// Parameters, scene construction and start files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "engine/integrate.hpp"
#include "engine/measure.hpp"
#include "engine/scene.hpp"
#include "engine/lammps_io.hpp"
#include "helpers.hpp"

namespace granstudy {
namespace {

TEST(Params, DefaultsAreThePapers) {
  SimParams p;
  EXPECT_EQ(p.kn, 2e5);
  EXPECT_DOUBLE_EQ(p.kt(), 2.0 / 7.0 * 2e5);
  EXPECT_EQ(p.eps, 0.88);
  EXPECT_EQ(p.gamma_t_effective(), 0.0);  // Hooke: the paper's gamma_t = 0
  EXPECT_EQ(p.mu, 0.5);
  EXPECT_EQ(p.phi_i, 0.13);
  EXPECT_EQ(p.ke_stop, 1e-8);
  EXPECT_EQ(p.Lx, 10.0);
  EXPECT_NEAR(p.dt(), 1.118e-4, 1e-7);  // "dt ~ 1e-4 at k_n = 2e5"
  // Every other field, as docs/model.md states it: SimParams() takes them
  // from the parameter table's rows, so a wrong row shows here.
  EXPECT_EQ(p.N, 5000);
  EXPECT_EQ(p.Ly, 10.0);
  EXPECT_EQ(p.seed, 1u);
  EXPECT_EQ(p.init_ke, 0.0);
  EXPECT_TRUE(p.bed);
  EXPECT_EQ(p.gravity, 1.0);
  EXPECT_EQ(p.start, "");
  EXPECT_EQ(p.contact, ContactLaw::hooke);
  EXPECT_EQ(p.kt_ratio, 2.0 / 7.0);
  EXPECT_LT(p.gamma_n, 0.0);  // derived from eps
  EXPECT_LT(p.gamma_t, 0.0);  // the law's default
  EXPECT_EQ(p.dt_factor, 0.05);
  EXPECT_EQ(p.max_steps, 100'000'000);
  EXPECT_EQ(p.ke_check_every, 1000);
  EXPECT_EQ(p.stall_time, 100.0);
  EXPECT_EQ(p.skin, 0.1);
  EXPECT_TRUE(p.fast_path);
  EXPECT_TRUE(p.tangential());
  EXPECT_EQ(p.bulk_bottom, 4.0);
  EXPECT_EQ(p.bulk_top, 4.0);
  EXPECT_EQ(p.tilt, 0.0);
  EXPECT_EQ(p.flow_tilt, 0.0);
  EXPECT_EQ(p.flow_time, 0.0);
  EXPECT_EQ(param_table().size(), 28u) << "a new key: add it here too";
}

TEST(Params, GammaNWinsOverEps) {
  SimParams p;
  set_param(p, "eps", "0.5");
  set_param(p, "gamma_n", "50");
  EXPECT_EQ(p.gamma_n_effective(), 50.0);
}

TEST(Params, BadKeysAndValuesNameThemselves) {
  SimParams p;
  auto why = [&](const char* k, const char* v) {
    try {
      set_param(p, k, v);
    } catch (const ParamError& e) {
      EXPECT_EQ(e.key, k);
      EXPECT_EQ(e.value, v);
      return e.why;
    }
    return std::string("accepted");
  };
  EXPECT_EQ(why("nonsense", "1"), "unknown parameter (`granstudy params` lists them)");
  EXPECT_EQ(why("kns", "1"), "unknown parameter (did you mean kn?)");
  EXPECT_EQ(why("phi_initial", "0.1"), "unknown parameter (`granstudy params` lists them)");
  EXPECT_EQ(why("ke_stpo", "1"), "unknown parameter (did you mean ke_stop?)");
  EXPECT_EQ(why("MU", "1"), "unknown parameter (did you mean mu?)");
  EXPECT_NE(why("kn", "-1"), "accepted");
  EXPECT_NE(why("kn", "abc"), "accepted");
  EXPECT_NE(why("eps", "0"), "accepted");
  EXPECT_NE(why("eps", "1.5"), "accepted");
  EXPECT_NE(why("mu", "-0.1"), "accepted");
  EXPECT_NE(why("phi_i", "0.35"), "accepted");
  EXPECT_NE(why("N", "0"), "accepted");
  EXPECT_NE(why("N", "2.5"), "accepted");
  EXPECT_NE(why("contact", "linear"), "accepted");
  EXPECT_NE(why("dt_factor", "nan"), "accepted");
  EXPECT_EQ(why("contact", "hertz"), "accepted");
  EXPECT_EQ(why("max_steps", "1e6"), "accepted");
  EXPECT_EQ(p.max_steps, 1000000);
  SimParams small;
  small.Lx = 3.0;
  EXPECT_THROW(validate(small), ParamError);
}

TEST(Params, HertzTangentialDampingHasTheNormalDampingRatio) {
  // Hertz's default gamma_t: for a dashpot beside a spring the damping ratio
  // is gamma / (2 sqrt(k/m)); gamma_t = gamma_n sqrt(k_t/k_n) gives the
  // tangential spring the normal one's ratio.
  SimParams p;
  set_param(p, "contact", "hertz");
  const double ratio_n = p.gamma_n_effective() / (2.0 * std::sqrt(p.kn));
  const double ratio_t = p.gamma_t_effective() / (2.0 * std::sqrt(p.kt()));
  EXPECT_GT(p.gamma_t_effective(), 0.0);
  EXPECT_NEAR(ratio_t, ratio_n, 1e-12 * ratio_n);
  // Given, it wins, for either law; 0 is the undamped tangential spring.
  set_param(p, "gamma_t", "0");
  EXPECT_EQ(p.gamma_t_effective(), 0.0);
  set_param(p, "contact", "hooke");
  set_param(p, "gamma_t", "12.5");
  EXPECT_EQ(p.gamma_t_effective(), 12.5);
  // In JSON the Hertz default is null; Hooke's is written as its value, 0,
  // so that a Hooke job's parameters (and identity) are what they were
  // before the default depended on the law.
  SimParams hooke, hertz;
  set_param(hertz, "contact", "hertz");
  EXPECT_EQ(params_to_json(hooke).at("gamma_t"), nlohmann::json(0.0));
  EXPECT_TRUE(params_to_json(hertz).at("gamma_t").is_null());
  SimParams back = params_from_json(params_to_json(hertz));
  EXPECT_EQ(back.gamma_t_effective(), hertz.gamma_t_effective());
  EXPECT_THROW(set_param(p, "gamma_t", "-1"), ParamError);
}

TEST(Params, JsonRoundTrip) {
  SimParams p;
  set_param(p, "mu", "0.25");
  set_param(p, "contact", "hertz");
  const auto j = params_to_json(p);
  SimParams q;
  for (const auto& [k, v] : j.items()) set_param_json(q, k, v);
  EXPECT_EQ(params_to_json(q), j);
  EXPECT_THROW(set_param_json(q, "mu", nlohmann::json("x")), ParamError);
}

TEST(Scene, BedLeavesNoHoleAGrainFitsThrough) {
  GrainState s;
  s.Lx = 7.3;
  s.Ly = 6.1;
  place_bed(s, 42);
  ASSERT_GT(s.size(), 20u);
  // A grain passes through z = 0 at (x, y) only if every bed centre is at least
  // d away (less its overlap). Probe a grid twice as fine as the builder's
  // covering sweep (h = 0.02, cover 0.9 d): every point is within 0.9 d + h/sqrt 2.
  double worst = 0.0;
  for (double x = 0; x < s.Lx; x += 0.01)
    for (double y = 0; y < s.Ly; y += 0.01) {
      double best = 1e9;
      for (const auto& c : s.x) {
        double dx = x - c.x, dy = y - c.y;
        dx -= s.Lx * std::round(dx / s.Lx);
        dy -= s.Ly * std::round(dy / s.Ly);
        best = std::min(best, std::sqrt(dx * dx + dy * dy));
      }
      worst = std::max(worst, best);
    }
  EXPECT_LT(worst, 0.9 + 0.02 / std::sqrt(2.0));
  // Bed spheres overlap each other by at most 0.1 d (only covering spheres do).
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      double dx = s.x[i].x - s.x[j].x, dy = s.x[i].y - s.x[j].y;
      dx -= s.Lx * std::round(dx / s.Lx);
      dy -= s.Ly * std::round(dy / s.Ly);
      EXPECT_GE(dx * dx + dy * dy, 0.81 - 1e-12);
    }
}

TEST(Scene, GrainsAreNonOverlappingAtPhiIWithExactInitialKE) {
  SimParams p;
  p.N = 2000;
  p.phi_i = 0.25;
  p.init_ke = 40.0;
  const GrainState s = build_scene(p);
  EXPECT_EQ(s.n_mobile, 2000u);
  EXPECT_TRUE(test::brute_force_contacts(s).empty());
  double zmax = 0;
  for (std::size_t i = 0; i < s.n_mobile; ++i) zmax = std::max(zmax, s.x[i].z);
  const double H = 2000 * std::numbers::pi / 6 / (0.25 * 100);
  EXPECT_LE(zmax, 0.5 + H - 0.5 + 1e-12);
  EXPECT_GT(zmax, 0.5 + H - 1.0);
  EXPECT_NEAR(ke_per_grain(s, true), 40.0, 1e-10);
  // Deterministic from the seed, different for another seed.
  const GrainState again = build_scene(p);
  EXPECT_EQ(s.x[17], again.x[17]);
  p.seed = 2;
  EXPECT_NE(build_scene(p).x[17], s.x[17]);
}

TEST(Scene, LammpsDataRoundTrip) {
  SimParams p;
  p.N = 200;
  p.Lx = p.Ly = 5.0;
  p.init_ke = 3.0;
  const GrainState s = build_scene(p);
  const auto path = (std::filesystem::temp_directory_path() / "granstudy_roundtrip.data").string();
  write_lammps_data(path, s);
  const GrainState r = read_lammps_data(path);
  ASSERT_EQ(r.size(), s.size());
  EXPECT_EQ(r.n_mobile, s.n_mobile);
  EXPECT_EQ(r.Lx, s.Lx);
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(r.x[i], s.x[i]);
    EXPECT_EQ(r.v[i], s.v[i]);
    EXPECT_NEAR(r.mass[i], 1.0, 1e-14);
    EXPECT_EQ(r.radius[i], 0.5);
  }
  std::filesystem::remove(path);
}

TEST(Scene, BadStartFilesNameFileAndLine) {
  const auto path = (std::filesystem::temp_directory_path() / "granstudy_bad.data").string();
  {
    std::ofstream out(path);
    out << "title\n\n3 atoms\n2 atom types\n0 10 xlo xhi\n0 10 ylo yhi\n0 10 zlo zhi\n\nAtoms # sphere\n\n"
           "1 1 1.0 1.9 1 1 1\n2 1 1.0 1.9 3 3 3\nbroken line\n";
  }
  try {
    read_lammps_data(path);
    FAIL() << "accepted a broken file";
  } catch (const StartFileError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":13"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_lammps_data(path + ".missing"), StartFileError);
  std::filesystem::remove(path);
}

TEST(Measure, SphereSlabVolumeIsExact) {
  const double V = 4.0 / 3.0 * std::numbers::pi * 0.125;
  EXPECT_NEAR(sphere_slab_volume(0.0, 0.5, -1, 1), V, 1e-15);
  EXPECT_NEAR(sphere_slab_volume(0.0, 0.5, 0, 1), V / 2, 1e-15);
  EXPECT_EQ(sphere_slab_volume(0.0, 0.5, 0.6, 1), 0.0);
  // Cap of height h: pi h^2 (3R - h)/3.
  EXPECT_NEAR(sphere_slab_volume(0.0, 0.5, 0.3, 2), std::numbers::pi * 0.04 * (1.5 - 0.2) / 3, 1e-15);
}

// Steinhardt, Nelson & Ronchetti's values (PRB 28, 784, 1983, table I):
// fcc 0.57452, hcp 0.48476, simple cubic 0.35355, bcc (8 nearest) 0.62854.
TEST(Measure, SteinhardtQ6OfTheCrystals) {
  const double s2 = std::sqrt(0.5);
  std::vector<Vec3> fcc;
  for (double a : {-s2, s2})
    for (double b : {-s2, s2}) fcc.insert(fcc.end(), {{a, b, 0}, {a, 0, b}, {0, a, b}});
  EXPECT_NEAR(steinhardt_q6(fcc), 0.57452, 5e-5);
  // The same lattice in its close-packed frame (layers A, B, C): q6 does not
  // see the rotation; hcp is the same but for the layer below (A B A).
  const double h = std::sqrt(2.0 / 3.0), rr = 1.0 / std::sqrt(3.0), deg = std::numbers::pi / 180.0;
  std::vector<Vec3> layered, hcp;
  for (int k = 0; k < 6; ++k) layered.push_back({std::cos(60.0 * k * deg), std::sin(60.0 * k * deg), 0});
  hcp = layered;
  for (double a : {30.0, 150.0, 270.0}) {
    layered.push_back({rr * std::cos(a * deg), rr * std::sin(a * deg), h});
    hcp.push_back({rr * std::cos(a * deg), rr * std::sin(a * deg), h});
    hcp.push_back({rr * std::cos(a * deg), rr * std::sin(a * deg), -h});
  }
  for (double a : {90.0, 210.0, 330.0}) layered.push_back({rr * std::cos(a * deg), rr * std::sin(a * deg), -h});
  EXPECT_NEAR(steinhardt_q6(layered), 0.57452, 5e-5);
  EXPECT_NEAR(steinhardt_q6(hcp), 0.48476, 5e-5);
  const std::vector<Vec3> sc = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  EXPECT_NEAR(steinhardt_q6(sc), 0.35355, 5e-5);
  std::vector<Vec3> bcc;
  for (double a : {-1.0, 1.0})
    for (double b : {-1.0, 1.0})
      for (double c : {-1.0, 1.0}) bcc.push_back({2.5 * a, 2.5 * b, 2.5 * c});  // any length
  EXPECT_NEAR(steinhardt_q6(bcc), 0.62854, 5e-5);
  EXPECT_DOUBLE_EQ(steinhardt_q6({{0, 0, 3}}), 1.0);
  EXPECT_EQ(steinhardt_q6({}), 0.0);
}

}  // namespace
}  // namespace granstudy
