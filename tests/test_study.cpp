// Study files: grid and cases expansion, job identity, and every kind of bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "study/identity.hpp"
#include "study/study.hpp"

namespace granstudy::study {
namespace {

using nlohmann::json;

Study parse(const std::string& text) { return parse_study(nlohmann::ordered_json::parse(text), "test.json", "."); }

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const StudyError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(Study, GridTimesCasesExpansion) {
  const Study s = parse(R"({
    "name": "fig2", "title": "t",
    "params": {"N": 500, "phi_i": 0.13},
    "grid": {"mu": [0, 0.1, 0.5], "eps": [0.88, 0.26], "seed": [1, 2]},
    "cases": [{"kn": 2e5, "ke_stop": 1e-8}, {"kn": 2e9, "ke_stop": 1e-11}]})");
  ASSERT_EQ(s.jobs.size(), 3u * 2 * 2 * 2);
  EXPECT_EQ(s.name, "fig2");
  // Grid axes expand in file order, the last one fastest.
  EXPECT_EQ(s.jobs[0].params.mu, 0.0);
  EXPECT_EQ(s.jobs[1].params.seed, 2u);
  EXPECT_EQ(s.jobs[2].params.eps, 0.26);
  // The last job is the last grid point of the last case.
  const Job& last = s.jobs.back();
  EXPECT_EQ(last.params.mu, 0.5);
  EXPECT_EQ(last.params.eps, 0.26);
  EXPECT_EQ(last.params.seed, 2u);
  EXPECT_EQ(last.params.kn, 2e9);
  EXPECT_EQ(last.params.ke_stop, 1e-11);
  EXPECT_EQ(last.params.N, 500);
  EXPECT_EQ(last.varying["mu"], 0.5);
  // All identities distinct.
  std::set<std::string> ids;
  for (const auto& j : s.jobs) ids.insert(j.id);
  EXPECT_EQ(ids.size(), s.jobs.size());
}

// Cases that spell out every key (a study assembled from others' jobs): a job
// is named by the keys that tell it apart; the others are the study's fixed
// keys (a case that leaves a key out has its default: 0.88 for eps).
TEST(Study, JobsAreNamedByTheKeysThatVary) {
  const Study s = parse(R"({"name": "c", "params": {"N": 60}, "cases": [
    {"mu": 0.5, "eps": 0.88, "kn": 2e5, "seed": 1},
    {"mu": 0.5, "eps": 0.88, "kn": 2e6, "seed": 1},
    {"mu": 0.5, "kn": 2e7, "seed": 2}]})");
  ASSERT_EQ(s.jobs.size(), 3u);
  for (const auto& j : s.jobs) {
    EXPECT_FALSE(j.varying.contains("mu")) << j.varying.dump();
    EXPECT_FALSE(j.varying.contains("eps")) << j.varying.dump();
    EXPECT_TRUE(j.varying.contains("kn") && j.varying.contains("seed")) << j.varying.dump();
  }
  EXPECT_EQ(s.fixed, nlohmann::json::parse(R"({"eps": 0.88, "mu": 0.5})"));
  // One job keeps its keys: nothing to tell it from.
  EXPECT_TRUE(parse(R"({"name": "o", "params": {"N": 60}, "cases": [{"mu": 0.5}]})").jobs[0].varying.contains("mu"));
}

TEST(Study, NoGridIsOneJob) {
  EXPECT_EQ(parse(R"({"name": "one", "params": {"N": 10}})").jobs.size(), 1u);
}

// A study may state its CPU hours (from measured job costs): read, and a value
// that is no positive number refused, naming the key.
TEST(Study, EstimatedCpuHoursIsReadOrRefused) {
  EXPECT_EQ(parse(R"({"name": "s", "params": {"N": 60}})").estimated_cpu_hours, 0.0);
  EXPECT_EQ(parse(R"({"name": "s", "estimated_cpu_hours": 6.5, "params": {"N": 60}})").estimated_cpu_hours, 6.5);
  for (const char* bad : {R"({"name": "s", "estimated_cpu_hours": 0})", R"({"name": "s", "estimated_cpu_hours": "6"})",
                          R"({"name": "s", "estimated_cpu_hours": -1})"}) {
    try {
      parse(bad);
      ADD_FAILURE() << bad;
    } catch (const StudyError& e) {
      EXPECT_NE(std::string(e.what()).find("estimated_cpu_hours"), std::string::npos) << e.what();
    }
  }
}

TEST(Identity, KeyOrderNumberFormAndDefaultsDoNotMatter) {
  const Study a = parse(R"({"name": "a", "params": {"N": 500, "mu": 1, "kn": 200000}})");
  const Study b = parse(R"({"name": "b", "params": {"kn": 2e5, "mu": 1.0, "N": 500.0, "eps": 0.88, "gamma_t": 0}})");
  EXPECT_EQ(a.jobs[0].id, b.jobs[0].id);
  const Study c = parse(R"({"name": "c", "params": {"N": 500, "mu": 1, "kn": 200001}})");
  EXPECT_NE(a.jobs[0].id, c.jobs[0].id);
  // Given gamma_n, eps has no effect and does not split the identity.
  const Study d1 = parse(R"({"name": "d", "params": {"gamma_n": 50, "eps": 0.5}})");
  const Study d2 = parse(R"({"name": "d", "params": {"gamma_n": 50}})");
  EXPECT_EQ(d1.jobs[0].id, d2.jobs[0].id);
  EXPECT_EQ(job_identity(SimParams{}).size(), 16u);
}

// job_identity hashes canonical_text, written without building the JSON
// object; it must be canonical_params' dump byte for byte, or every job id
// of every database would change.
TEST(Identity, CanonicalTextIsTheDump) {
  std::vector<SimParams> cases(1);
  auto add = [&](auto change) {
    SimParams p;
    change(p);
    cases.push_back(p);
  };
  add([](SimParams& p) { p.mu = 0; });
  add([](SimParams& p) { p.kn = 2e9, p.ke_stop = 1e-11, p.eps = 0.26; });
  add([](SimParams& p) { p.gamma_n = 57.5; });                        // eps dropped
  add([](SimParams& p) { p.stall_time = 300; });                      // stall_time kept
  add([](SimParams& p) { p.contact = ContactLaw::hertz, p.gamma_t = -1; });  // gamma_t null
  add([](SimParams& p) { p.phi_i = 0.1 + 1e-17, p.seed = 123456789, p.Lx = 1.0 / 3.0; });
  add([](SimParams& p) { p.max_steps = 1'000'000'000'000, p.fast_path = false, p.bed = false; });
  add([](SimParams& p) { p.init_ke = 1e-300, p.kt_ratio = 0; });
  for (const SimParams& p : cases) {
    EXPECT_EQ(study::canonical_text(p), study::canonical_params(p).dump());
    EXPECT_EQ(study::job_identity(p).size(), 16u);
  }
  // The id the committed results give this fig7_tall job (studies/results/fig7_tall.db).
  SimParams fig7;
  fig7.N = 5000, fig7.mu = 0, fig7.kn = 200000.0, fig7.ke_stop = 1e-08, fig7.seed = 1, fig7.phi_i = 0.13;
  EXPECT_EQ(study::job_identity(fig7), "0e0532bc1d82b752");
}

TEST(Identity, ExtendingAGridReusesEveryJob) {
  const Study small = parse(R"({"name": "s", "grid": {"mu": [0, 0.5], "seed": [1]}})");
  const Study big = parse(R"({"name": "b", "grid": {"seed": [1, 2], "mu": [0, 0.2, 0.5]}})");
  std::set<std::string> ids;
  for (const auto& j : big.jobs) ids.insert(j.id);
  for (const auto& j : small.jobs) EXPECT_TRUE(ids.count(j.id)) << j.id;
}

TEST(Identity, StartFileEntersByContent) {
  const auto dir = std::filesystem::temp_directory_path() / "granstudy_identity";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "a.data") << "same";
  std::ofstream(dir / "b.data") << "same";
  std::ofstream(dir / "c.data") << "other";
  auto id = [&](const char* f) {
    SimParams p;
    p.start = (dir / f).string();
    return job_identity(p);
  };
  EXPECT_EQ(id("a.data"), id("b.data"));
  EXPECT_NE(id("a.data"), id("c.data"));
  std::filesystem::remove_all(dir);
}

TEST(StudyErrors, EachNamesFileKeyValueAndWhy) {
  auto expect = [&](const std::string& text, const std::string& where, const std::string& why) {
    const std::string e = error_of(text);
    EXPECT_NE(e.find("test.json"), std::string::npos) << e;
    EXPECT_NE(e.find(where), std::string::npos) << e;
    EXPECT_NE(e.find(why), std::string::npos) << e;
  };
  expect(R"({"name": "x", "params": {"kn": 0}})", "params.kn = 0", "must be > 0");
  expect(R"({"name": "x", "params": {"phi_i": 0.35}})", "params.phi_i = 0.35", "0 < phi_i < 0.35");
  expect(R"({"name": "x", "grid": {"eps": [0.5, 1.2]}})", "grid.eps[1] = 1.2", "(0, 1]");
  expect(R"({"name": "x", "grid": {"eps": [0]}})", "grid.eps[0] = 0", "(0, 1]");
  expect(R"({"name": "x", "params": {"mu": -1}})", "params.mu = -1", ">= 0");
  expect(R"({"name": "x", "params": {"N": 0}})", "params.N = 0", "between 1");
  expect(R"({"name": "x", "params": {"Lx": 2}})", "Lx", "box too small");
  expect(R"({"name": "x", "params": {"frobnicate": 1}})", "params.frobnicate", "unknown parameter");
  expect(R"({"name": "x", "grid": {"frobnicate": [1]}})", "grid.frobnicate", "unknown parameter");
  expect(R"({"name": "x", "gird": {}})", "gird", "unknown key");
  expect(R"({"name": "x", "params": {"mu": "high"}})", "params.mu = \"high\"", "expected a number");
  expect(R"({"name": "x", "params": {"N": 2.5}})", "params.N = 2.5", "expected an integer");
  expect(R"({"name": "x", "params": []})", "params", "must be an object");
  expect(R"({"name": "x", "grid": {"mu": 0.5}})", "grid.mu = 0.5", "list of values");
  expect(R"({"name": "x", "grid": {"mu": []}})", "grid.mu = []", "empty grid axis");
  expect(R"({"name": "x", "cases": []})", "cases = []", "empty cases");
  expect(R"({"name": "x", "grid": {"mu": [1]}, "cases": [{"mu": 2}]})", "cases[0].mu", "also a grid axis");
  expect(R"({"title": "no name"})", "name", "non-empty string");
  expect(R"({"name": "bad name!"})", "name", "letters, digits");
  expect(R"({"name": "x", "params": {"start": "/nonexistent/start.data"}})", "params.start", "does not exist");
  std::string absurd = R"({"name": "x", "grid": {)";
  const char* keys[] = {"seed", "mu", "eps", "kn", "phi_i"};
  for (int k = 0; k < 5; ++k) {
    absurd += std::string(k ? ", " : "") + "\"" + keys[k] + "\": [";
    for (int v = 0; v < 20; ++v) absurd += std::string(v ? ", " : "") + std::to_string(k == 0 ? v : 0.01 * (v + 1));
    absurd += "]";
  }
  absurd += "}}";
  expect(absurd, "grid", "more than 100000 jobs");
}

TEST(StudyErrors, MalformedJsonNamesTheLine) {
  const auto path = std::filesystem::temp_directory_path() / "granstudy_malformed.json";
  std::ofstream(path) << "{\n  \"name\": \"x\",\n  \"params\": {\"mu\": 0.5,}\n}\n";
  try {
    load_study(path.string());
    FAIL();
  } catch (const StudyError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("malformed JSON"), std::string::npos);
  }
  std::filesystem::remove(path);
  EXPECT_THROW(load_study("/nonexistent/study.json"), StudyError);
}

}  // namespace
}  // namespace granstudy::study
