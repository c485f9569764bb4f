#include "runtime/image/svg_plot.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "format/common/xml_escape.h"

namespace cylacc {
namespace {

// Distinguishable on white and for the common colour-vision deficiencies (Okabe and Ito's palette).
constexpr const char* kPalette[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                    "#E69F00", "#56B4E9", "#000000", "#F0E442"};

std::string tick_label(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
}

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    return buf;
}

bool plottable(const PlotPoint& p) { return std::isfinite(p.x) && std::isfinite(p.y) && p.x > 0 && p.y > 0; }

// One log axis: data range padded by a tenth of a decade each side (so end points are not on
// the frame), or a decade around a single value.
struct LogAxis {
    double lo = 1, hi = 10;
    double pixel_lo = 0, pixel_hi = 1;  // where lo and hi land

    LogAxis(double data_lo, double data_hi, double p_lo, double p_hi) : pixel_lo(p_lo), pixel_hi(p_hi) {
        if (!(data_lo > 0 && data_hi >= data_lo && std::isfinite(data_hi))) data_lo = 1, data_hi = 10;
        const double span = std::log10(data_hi) - std::log10(data_lo);
        const double pad = span > 0 ? std::max(0.1, 0.05 * span) : 0.5;
        lo = data_lo * std::pow(10.0, -pad);
        hi = data_hi * std::pow(10.0, pad);
    }
    double map(double v) const {
        const double f = (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo));
        return pixel_lo + f * (pixel_hi - pixel_lo);
    }
};

}  // namespace

std::vector<double> log_ticks(double lo, double hi) {
    assert(lo > 0 && hi >= lo);
    const auto ticks_with = [&](std::initializer_list<int> mantissas) {
        std::vector<double> out;
        const int first = int(std::floor(std::log10(lo))) - 1, last = int(std::ceil(std::log10(hi))) + 1;
        for (int e = first; e <= last; ++e)
            for (int m : mantissas) {
                const double v = m * std::pow(10.0, e);
                // A relative tolerance: lo and hi are often exactly a tick, computed with rounding.
                if (v >= lo * (1 - 1e-12) && v <= hi * (1 + 1e-12)) out.push_back(v);
            }
        return out;
    };
    std::vector<double> ticks = ticks_with({1});
    if (ticks.size() < 3) ticks = ticks_with({1, 2, 5});
    if (ticks.size() < 2) ticks = ticks_with({1, 2, 3, 4, 5, 6, 7, 8, 9});
    return ticks;
}

std::string render_svg(const LogLogPlot& plot) {
    constexpr double kLeft = 84, kTop = 40, kBottom = 64, kLegendWidth = 210;
    const double w = plot.width, h = plot.height;
    const double x0 = kLeft, x1 = w - kLegendWidth, y0 = h - kBottom, y1 = kTop;

    double xlo = std::numeric_limits<double>::infinity(), xhi = 0, ylo = xlo, yhi = 0;
    for (const PlotCurve& c : plot.curves)
        for (const PlotPoint& p : c.points)
            if (plottable(p)) xlo = std::min(xlo, p.x), xhi = std::max(xhi, p.x), ylo = std::min(ylo, p.y), yhi = std::max(yhi, p.y);
    const LogAxis ax(xlo, xhi, x0, x1), ay(ylo, yhi, y0, y1);

    std::ostringstream s;
    s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << plot.width << "\" height=\"" << plot.height
      << "\" viewBox=\"0 0 " << plot.width << " " << plot.height << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect x=\"0\" y=\"0\" width=\"" << plot.width << "\" height=\"" << plot.height << "\" fill=\"white\"/>\n"
      << "<text x=\"" << num((x0 + x1) / 2) << "\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">"
      << xml_escape(plot.title) << "</text>\n";

    // Grid lines and tick labels.
    s << "<g stroke=\"#dddddd\" stroke-width=\"1\">\n";
    const std::vector<double> xt = log_ticks(ax.lo, ax.hi), yt = log_ticks(ay.lo, ay.hi);
    for (double t : xt) s << "<line x1=\"" << num(ax.map(t)) << "\" y1=\"" << num(y0) << "\" x2=\"" << num(ax.map(t)) << "\" y2=\"" << num(y1) << "\"/>\n";
    for (double t : yt) s << "<line x1=\"" << num(x0) << "\" y1=\"" << num(ay.map(t)) << "\" x2=\"" << num(x1) << "\" y2=\"" << num(ay.map(t)) << "\"/>\n";
    s << "</g>\n<g fill=\"#333333\">\n";
    for (double t : xt)
        s << "<text x=\"" << num(ax.map(t)) << "\" y=\"" << num(y0 + 18) << "\" text-anchor=\"middle\">" << tick_label(t) << "</text>\n";
    for (double t : yt)
        s << "<text x=\"" << num(x0 - 6) << "\" y=\"" << num(ay.map(t) + 4) << "\" text-anchor=\"end\">" << tick_label(t) << "</text>\n";
    s << "</g>\n"
      << "<rect x=\"" << num(x0) << "\" y=\"" << num(y1) << "\" width=\"" << num(x1 - x0) << "\" height=\"" << num(y0 - y1)
      << "\" fill=\"none\" stroke=\"#333333\"/>\n"
      << "<text x=\"" << num((x0 + x1) / 2) << "\" y=\"" << num(h - 20) << "\" text-anchor=\"middle\">" << xml_escape(plot.x_label)
      << "</text>\n"
      << "<text x=\"20\" y=\"" << num((y0 + y1) / 2) << "\" text-anchor=\"middle\" transform=\"rotate(-90 20 "
      << num((y0 + y1) / 2) << ")\">" << xml_escape(plot.y_label) << "</text>\n";

    // The front first, so the curves draw over it.
    std::vector<PlotPoint> front;
    for (const PlotPoint& p : plot.front)
        if (plottable(p)) front.push_back(p);
    if (!front.empty()) {
        s << "<polyline fill=\"none\" stroke=\"#999999\" stroke-width=\"6\" stroke-opacity=\"0.5\" "
             "stroke-linejoin=\"round\" stroke-dasharray=\"2 6\" stroke-linecap=\"round\" points=\"";
        for (const PlotPoint& p : front) s << num(ax.map(p.x)) << "," << num(ay.map(p.y)) << " ";
        s << "\"/>\n";
    }

    for (std::size_t i = 0; i < plot.curves.size(); ++i) {
        const PlotCurve& c = plot.curves[i];
        const char* colour = kPalette[i % std::size(kPalette)];
        s << "<g stroke=\"" << colour << "\" fill=\"" << colour << "\">\n<title>" << xml_escape(c.name) << "</title>\n";
        s << "<polyline fill=\"none\" stroke-width=\"1.5\" points=\"";
        for (const PlotPoint& p : c.points)
            if (plottable(p)) s << num(ax.map(p.x)) << "," << num(ay.map(p.y)) << " ";
        s << "\"/>\n";
        for (const PlotPoint& p : c.points) {
            if (!plottable(p)) continue;
            const double px = ax.map(p.x), py = ay.map(p.y);
            s << "<circle cx=\"" << num(px) << "\" cy=\"" << num(py) << "\" r=\"3\"/>\n";
            if (p.marked)
                s << "<circle cx=\"" << num(px) << "\" cy=\"" << num(py) << "\" r=\"7\" fill=\"none\" stroke-width=\"1.5\"/>\n";
            if (!p.label.empty())
                s << "<text x=\"" << num(px + 8) << "\" y=\"" << num(py - 6) << "\" stroke=\"none\" font-size=\"10\">"
                  << xml_escape(p.label) << "</text>\n";
        }
        s << "</g>\n";
    }

    // Legend.
    const double lx = x1 + 16;
    double ly = y1 + 8;
    for (std::size_t i = 0; i < plot.curves.size(); ++i, ly += 20) {
        const char* colour = kPalette[i % std::size(kPalette)];
        s << "<line x1=\"" << num(lx) << "\" y1=\"" << num(ly) << "\" x2=\"" << num(lx + 24) << "\" y2=\"" << num(ly)
          << "\" stroke=\"" << colour << "\" stroke-width=\"1.5\"/>\n"
          << "<circle cx=\"" << num(lx + 12) << "\" cy=\"" << num(ly) << "\" r=\"3\" fill=\"" << colour << "\"/>\n"
          << "<text x=\"" << num(lx + 32) << "\" y=\"" << num(ly + 4) << "\">" << xml_escape(plot.curves[i].name) << "</text>\n";
    }
    if (!front.empty()) {
        s << "<circle cx=\"" << num(lx + 12) << "\" cy=\"" << num(ly) << "\" r=\"7\" fill=\"none\" stroke=\"#333333\" stroke-width=\"1.5\"/>\n"
          << "<text x=\"" << num(lx + 32) << "\" y=\"" << num(ly + 4) << "\">" << xml_escape(plot.front_name) << "</text>\n";
    }
    s << "</svg>\n";
    return s.str();
}

}  // namespace cylacc
