// A log-log scatter plot of error against cost as an SVG file, with a set of points (a Pareto front)
// filled and joined; no plotting library needed, and it shows in a browser and in markdown.
#pragma once
#include <string>
#include <vector>

namespace flotsam {

struct PlotPoint {
  double x, y;        // > 0 (points that are not are left out)
  std::string label;  // written beside the point
  bool marked = false;  // on the front: filled and joined in x order
};

void write_loglog_svg(const std::string& path, const std::string& title, const std::string& x_label,
                      const std::string& y_label, const std::vector<PlotPoint>& points);

// Marks the points no other point beats in both x and y (lower is better in each).
void mark_pareto_front(std::vector<PlotPoint>& points);

}  // namespace flotsam
