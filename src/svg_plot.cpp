#include "svg_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace flotsam {

namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

std::string decade(int e) {
  if (e >= -2 && e <= 3) return fmt::format("{:g}", std::pow(10.0, e));
  return fmt::format("1e{}", e);
}

}  // namespace

void mark_pareto_front(std::vector<PlotPoint>& points) {
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return points[a].x < points[b].x || (points[a].x == points[b].x && points[a].y < points[b].y);
  });
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k : order) {
    auto& p = points[k];
    p.marked = p.x > 0 && p.y > 0 && std::isfinite(p.x) && std::isfinite(p.y) && p.y < best;
    if (p.marked) best = p.y;
  }
}

void write_loglog_svg(const std::string& path, const std::string& title, const std::string& x_label,
                      const std::string& y_label, const std::vector<PlotPoint>& points) {
  std::vector<PlotPoint> shown;
  for (const auto& p : points)
    if (p.x > 0 && p.y > 0 && std::isfinite(p.x) && std::isfinite(p.y)) shown.push_back(p);
  const double W = 640, H = 420, left = 80, right = 24, top = 44, bottom = 56;
  double x0 = 1, x1 = 10, y0 = 1, y1 = 10;
  if (!shown.empty()) {
    auto [xa, xb] = std::minmax_element(shown.begin(), shown.end(), [](auto& a, auto& b) { return a.x < b.x; });
    auto [ya, yb] = std::minmax_element(shown.begin(), shown.end(), [](auto& a, auto& b) { return a.y < b.y; });
    x0 = std::floor(std::log10(xa->x)), x1 = std::ceil(std::log10(xb->x));
    y0 = std::floor(std::log10(ya->y)), y1 = std::ceil(std::log10(yb->y));
    if (x1 <= x0) x1 = x0 + 1;
    if (y1 <= y0) y1 = y0 + 1;
  } else {
    x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  }
  const auto X = [&](double x) { return left + (std::log10(x) - x0) / (x1 - x0) * (W - left - right); };
  const auto Y = [&](double y) { return H - bottom - (std::log10(y) - y0) / (y1 - y0) * (H - top - bottom); };
  std::ofstream out(path);
  if (!out) throw std::runtime_error(fmt::format("cannot write the plot {}", path));
  out << fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" "
                     "font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
                     W, H);
  out << fmt::format("<text x=\"{}\" y=\"24\" text-anchor=\"middle\" font-size=\"14\">{}</text>\n", W / 2, escape(title));
  // decades, with the 2..9 minor lines fainter
  for (int e = static_cast<int>(x0); e <= static_cast<int>(x1); ++e) {
    for (int m = 1; m <= (e < x1 ? 9 : 1); ++m) {
      const double x = X(m * std::pow(10.0, e));
      out << fmt::format("<line x1=\"{:.1f}\" y1=\"{}\" x2=\"{:.1f}\" y2=\"{}\" stroke=\"{}\"/>\n", x, top, x, H - bottom,
                         m == 1 ? "#bbb" : "#eee");
    }
    out << fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", X(std::pow(10.0, e)),
                       H - bottom + 18, decade(e));
  }
  for (int e = static_cast<int>(y0); e <= static_cast<int>(y1); ++e) {
    for (int m = 1; m <= (e < y1 ? 9 : 1); ++m) {
      const double y = Y(m * std::pow(10.0, e));
      out << fmt::format("<line x1=\"{}\" y1=\"{:.1f}\" x2=\"{}\" y2=\"{:.1f}\" stroke=\"{}\"/>\n", left, y, W - right, y,
                         m == 1 ? "#bbb" : "#eee");
    }
    out << fmt::format("<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text>\n", left - 6, Y(std::pow(10.0, e)) + 4,
                       decade(e));
  }
  out << fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>\n", left, top,
                     W - left - right, H - top - bottom);
  out << fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", (left + W - right) / 2, H - 14,
                     escape(x_label));
  out << fmt::format("<text x=\"18\" y=\"{}\" text-anchor=\"middle\" transform=\"rotate(-90 18 {})\">{}</text>\n",
                     (top + H - bottom) / 2, (top + H - bottom) / 2, escape(y_label));
  // the front, joined in x order, then every point
  std::vector<PlotPoint> front;
  for (const auto& p : shown)
    if (p.marked) front.push_back(p);
  std::sort(front.begin(), front.end(), [](auto& a, auto& b) { return a.x < b.x; });
  if (front.size() > 1) {
    out << "<polyline fill=\"none\" stroke=\"#c33\" stroke-width=\"1.5\" points=\"";
    for (const auto& p : front) out << fmt::format("{:.1f},{:.1f} ", X(p.x), Y(p.y));
    out << "\"/>\n";
  }
  for (const auto& p : shown) {
    out << fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4.5\" fill=\"{}\" stroke=\"{}\" stroke-width=\"1.5\"/>\n",
                       X(p.x), Y(p.y), p.marked ? "#c33" : "none", p.marked ? "#c33" : "#336");
    out << fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"11\">{}</text>\n", X(p.x) + 7, Y(p.y) - 5,
                       escape(p.label));
  }
  out << fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"11\" fill=\"#c33\" text-anchor=\"end\">filled: Pareto front "
                     "(no run both faster and more accurate)</text>\n",
                     W - right - 4, top + 14);
  out << "</svg>\n";
}

}  // namespace flotsam
