#include "report/svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace granstudy::report {

namespace {

constexpr const char* kPalette[] = {"#000000", "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9"};
constexpr double kWidth = 640, kLeft = 70, kRight = 20, kTop = 34, kPlotHeight = 300, kLegendRow = 18;

std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", x);
  return b;
}

std::string escape(const std::string& s) { return xml_escape(s); }

struct Axis {
  double lo = 0, hi = 1;
  bool log = false;
  double to_unit(double v) const {  // 0 at lo, 1 at hi
    return log ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo)) : (v - lo) / (hi - lo);
  }
};

Axis axis_of(const std::vector<double>& values, bool log, const std::optional<std::array<double, 2>>& given) {
  Axis a;
  a.log = log;
  if (given) {
    a.lo = (*given)[0];
    a.hi = (*given)[1];
    return a;
  }
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values)
    if (std::isfinite(v) && (!log || v > 0)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (!std::isfinite(lo)) lo = log ? 1 : 0, hi = log ? 10 : 1;
  if (log) {
    a.lo = std::pow(10.0, std::floor(std::log10(lo)));
    a.hi = std::pow(10.0, std::ceil(std::log10(hi)));
    if (a.hi <= a.lo) a.hi = a.lo * 10;
  } else {
    const double pad = hi > lo ? 0.06 * (hi - lo) : std::max(0.05 * std::abs(lo), 0.01);
    a.lo = lo - pad;
    a.hi = hi + pad;
  }
  return a;
}

std::vector<std::pair<double, std::string>> ticks_of(const Axis& a) {
  std::vector<std::pair<double, std::string>> t;
  char b[32];
  if (a.log) {
    for (int e = static_cast<int>(std::lround(std::log10(a.lo))); e <= static_cast<int>(std::lround(std::log10(a.hi))); ++e) {
      std::snprintf(b, sizeof b, "10^%d", e);
      t.emplace_back(std::pow(10.0, e), b);
    }
    return t;
  }
  const double raw = (a.hi - a.lo) / 8, mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  const int digits = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
  for (double v = std::ceil(a.lo / step - 1e-9) * step; v <= a.hi + 1e-9 * step; v += step) {
    std::snprintf(b, sizeof b, "%.*f", digits, std::abs(v) < 1e-12 * step ? 0.0 : v);
    t.emplace_back(v, b);
  }
  return t;
}

// "10^-4" as 10 with a raised exponent.
std::string tick_text(const std::string& s) {
  const auto caret = s.find('^');
  if (caret == std::string::npos) return escape(s);
  return escape(s.substr(0, caret)) + "<tspan dy=\"-6\" font-size=\"9\">" + escape(s.substr(caret + 1)) + "</tspan>";
}

std::string marker(int kind, double x, double y, const char* colour) {
  std::ostringstream o;
  const double r = 4;
  switch (kind % 4) {
    case 1:
      o << "<path d=\"M" << num(x) << " " << num(y - r - 1) << " L" << num(x + r + 0.5) << " " << num(y + r - 1)
        << " L" << num(x - r - 0.5) << " " << num(y + r - 1) << " Z\" fill=\"" << colour << "\"/>";
      break;
    case 2:
      o << "<rect x=\"" << num(x - r) << "\" y=\"" << num(y - r) << "\" width=\"" << num(2 * r) << "\" height=\""
        << num(2 * r) << "\" fill=\"" << colour << "\"/>";
      break;
    case 3:
      o << "<path d=\"M" << num(x) << " " << num(y - r - 1) << " L" << num(x + r + 1) << " " << num(y) << " L"
        << num(x) << " " << num(y + r + 1) << " L" << num(x - r - 1) << " " << num(y) << " Z\" fill=\"" << colour
        << "\"/>";
      break;
    default:
      o << "<circle cx=\"" << num(x) << "\" cy=\"" << num(y) << "\" r=\"" << num(r) << "\" fill=\"" << colour << "\"/>";
  }
  return o.str();
}

}  // namespace

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '&') o += "&amp;";
    else if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

std::string render_svg(const SvgPlot& p) {
  std::vector<double> xs, ys;
  for (const auto& s : p.series)
    for (const auto& q : s.pts) {
      xs.push_back(q[0]);
      ys.push_back(q[1]);
      if (std::isfinite(q[2]) && q[2] > 0) {
        ys.push_back(q[1] - q[2]);
        ys.push_back(q[1] + q[2]);
      }
    }
  const Axis ax = axis_of(xs, p.logx, p.xrange), ay = axis_of(ys, p.logy, p.yrange);
  const double pw = kWidth - kLeft - kRight;
  std::size_t legend = 0;
  for (const auto& s : p.series)
    if (!s.name.empty()) ++legend;
  const double height = kTop + kPlotHeight + 44 + kLegendRow * static_cast<double>(legend) + 8;
  auto X = [&](double v) { return kLeft + pw * ax.to_unit(v); };
  auto Y = [&](double v) { return kTop + kPlotHeight * (1 - ay.to_unit(v)); };
  auto inside = [&](double x, double y) {
    return std::isfinite(x) && std::isfinite(y) && (!ax.log || x > 0) && (!ay.log || y > 0) && x >= ax.lo &&
           x <= ax.hi && y >= ay.lo && y <= ay.hi;
  };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " << num(kWidth) << " " << num(height)
    << "\" width=\"" << num(kWidth) << "\" height=\"" << num(height)
    << "\" font-family=\"sans-serif\" font-size=\"11\" role=\"img\">\n";
  o << "<title>" << escape(p.title) << "</title>\n";
  o << "<text x=\"" << num(kWidth / 2) << "\" y=\"18\" text-anchor=\"middle\" font-size=\"13\">" << escape(p.title)
    << "</text>\n";
  o << "<rect x=\"" << num(kLeft) << "\" y=\"" << num(kTop) << "\" width=\"" << num(pw) << "\" height=\""
    << num(kPlotHeight) << "\" fill=\"none\" stroke=\"#444\"/>\n";
  const auto xt = p.xticks.empty() ? ticks_of(ax) : p.xticks;
  for (const auto& [v, label] : xt) {
    if (!(v >= ax.lo && v <= ax.hi)) continue;
    const double x = X(v);
    o << "<line x1=\"" << num(x) << "\" y1=\"" << num(kTop) << "\" x2=\"" << num(x) << "\" y2=\""
      << num(kTop + kPlotHeight) << "\" stroke=\"#ddd\"/>";
    o << "<text x=\"" << num(x) << "\" y=\"" << num(kTop + kPlotHeight + 15) << "\" text-anchor=\"middle\">"
      << tick_text(label) << "</text>\n";
  }
  for (const auto& [v, label] : ticks_of(ay)) {
    const double y = Y(v);
    o << "<line x1=\"" << num(kLeft) << "\" y1=\"" << num(y) << "\" x2=\"" << num(kLeft + pw) << "\" y2=\"" << num(y)
      << "\" stroke=\"#ddd\"/>";
    o << "<text x=\"" << num(kLeft - 6) << "\" y=\"" << num(y + 4) << "\" text-anchor=\"end\">" << tick_text(label)
      << "</text>\n";
  }
  o << "<text x=\"" << num(kLeft + pw / 2) << "\" y=\"" << num(kTop + kPlotHeight + 34)
    << "\" text-anchor=\"middle\">" << escape(p.xlabel) << "</text>\n";
  o << "<text transform=\"translate(16 " << num(kTop + kPlotHeight / 2) << ") rotate(-90)\" text-anchor=\"middle\">"
    << escape(p.ylabel) << "</text>\n";
  std::size_t row = 0;
  for (const auto& s : p.series) {
    const char* colour = kPalette[static_cast<std::size_t>(s.colour) % std::size(kPalette)];
    if (s.light) o << "<g opacity=\"0.4\">";
    if (s.line) {
      std::string d;
      for (const auto& q : s.pts)
        if (inside(q[0], q[1])) d += (d.empty() ? "M" : " L") + num(X(q[0])) + " " + num(Y(q[1]));
      if (!d.empty())
        o << "<path d=\"" << d << "\" fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"1.5\""
          << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << "/>\n";
    } else {
      for (const auto& q : s.pts) {
        if (!inside(q[0], q[1])) continue;
        if (std::isfinite(q[2]) && q[2] > 0) {
          const double lo = std::max(q[1] - q[2], ay.log ? ay.lo : -1e300), hi = std::min(q[1] + q[2], ay.hi);
          o << "<line x1=\"" << num(X(q[0])) << "\" y1=\"" << num(Y(std::max(lo, ay.lo))) << "\" x2=\""
            << num(X(q[0])) << "\" y2=\"" << num(Y(hi)) << "\" stroke=\"" << colour << "\"/>";
        }
        o << marker(s.marker, X(q[0]), Y(q[1]), colour) << "\n";
      }
    }
    if (s.light) o << "</g>\n";
    if (s.name.empty()) continue;
    const double ly = kTop + kPlotHeight + 50 + kLegendRow * static_cast<double>(row++);
    if (s.light) o << "<g opacity=\"0.4\">";
    if (s.line)
      o << "<line x1=\"" << num(kLeft) << "\" y1=\"" << num(ly - 4) << "\" x2=\"" << num(kLeft + 24) << "\" y2=\""
        << num(ly - 4) << "\" stroke=\"" << colour << "\" stroke-width=\"1.5\""
        << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << "/>";
    else
      o << marker(s.marker, kLeft + 12, ly - 4, colour);
    if (s.light) o << "</g>";
    o << "<text x=\"" << num(kLeft + 32) << "\" y=\"" << num(ly) << "\">" << escape(s.name) << "</text>\n";
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace granstudy::report
