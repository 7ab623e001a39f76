// Plots for the ground tools: the data go to a small CSV, ground/plot/lfe_plot.py (matplotlib)
// draws them. One route for every figure; without python3 or matplotlib the tools still write
// their data and say why there is no figure.
#pragma once

#include <string>
#include <vector>

namespace lfe::sim {

struct PlotSeries {
  std::string name;       // panel name; "NAME:fit" is drawn as a line in NAME's panel
  std::vector<double> y;  // one value per x (NaN: gap)
};

struct PlotRequest {
  std::string png;
  std::string title, xlabel, ylabel;
  std::vector<double> x;
  std::vector<PlotSeries> series;
  size_t max_points = 20000;  // longer series are decimated by a constant stride
};

// Draws the figures, one script run for all. Returns an empty string on success, else why there
// is no figure (python3 missing, matplotlib missing, the script failed). The script is
// $LFE_PLOT_SCRIPT if set, else lfe_plot.py beside the running executable (an installed tree's
// bin/), else the source tree's ground/plot/lfe_plot.py (a build tree); the interpreter
// $LFE_PYTHON, else /usr/bin/python3.
std::string plotPanels(const std::vector<PlotRequest>& requests);

}  // namespace lfe::sim
