// The report's statistics against tabulated values, and its SVG plotter's
// determinism and escaping (the end-to-end checks are tests/report_*.sh).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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
