#pragma once
// A log-log line plot as a self-contained SVG document: curves of labelled points, some points
// marked, an optional front drawn through given points, decade ticks with labels on both axes.
// What cylacc-render --sweep draws error against time with; no plotting library is involved so
// the file opens anywhere (browsers, Inkscape) and the output is identical from run to run.
#include <string>
#include <vector>

namespace cylacc {

struct PlotPoint {
    double x = 0, y = 0;  // both > 0 (log axes); other points are left out of the plot
    std::string label;    // drawn beside the point; may be empty
    bool marked = false;  // drawn as a ring around the point (the Pareto front, say)
};

struct PlotCurve {
    std::string name;  // the legend's entry
    std::vector<PlotPoint> points;  // joined in this order
};

struct LogLogPlot {
    std::string title;
    std::string x_label, y_label;
    std::vector<PlotCurve> curves;
    // A dashed polyline through these (x, y) points, drawn under the curves; empty: none.
    std::vector<PlotPoint> front;
    std::string front_name = "Pareto front";
    int width = 800, height = 520;  // pixels
};

// The SVG text. Text is XML-escaped; colours cycle through a fixed palette of eight.
std::string render_svg(const LogLogPlot& plot);

// The ticks of one log axis over [lo, hi] (0 < lo <= hi), ascending: the powers of ten inside it,
// or with fewer than three of those the 1-2-5 steps, or with fewer than two of those every
// integer multiple of a power of ten (1..9). Exposed for tests.
std::vector<double> log_ticks(double lo, double hi);

}  // namespace cylacc
