#pragma once
// cylacc-render --sweep: one view rendered over a range of sampling distances, for several
// structures and interpolations, each render timed and compared with a reference image, so the
// cost of accuracy can be read off one table or one plot.
//
// The reference is the double-precision CPU renderer at a much finer step (default the finest
// swept step / 4) through one stored structure: point location is exact whatever the structure,
// so the reference is the same image for every structure and only the sampling differs. Every
// render, reference included, uses one opacity normalisation length (RenderRequest's
// settings.reference_step), so a finer step converges to the same image instead of a more opaque one.
// There is one reference per interpolation swept: IDW and trilinear are different fields.
//
// Error is measured on the linear premultiplied RGBA of every pixel (the four components
// pooled): RMSE, maximum absolute difference and PSNR with peak 1.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "runtime/render/render_job.h"

namespace cylacc {

struct SweepConfig {
    // The view: size, camera, field, frame, transfer function, range, device, GPU name, threads,
    // termination. Its structure and its settings' step, reference_step and interpolation are
    // not used.
    RenderRequest view;
    std::vector<double> steps;                  // empty: the default step × 4, 2, 1, 0.5
    std::vector<StructureKind> structures;      // empty: every stored structure
    std::vector<Interpolation> interpolations;  // empty: trilinear
    double reference_step = 0;                  // the reference's sampling; 0: finest step / 4
    // Called after each render with the fraction of renders done (a reference counts as one).
    std::function<void(double)> progress;
};

struct ImageError {
    double rmse = 0;
    double max_error = 0;
    std::optional<double> psnr;  // unset for identical images (infinite)
};

// `image` against `reference` (same size; asserted).
ImageError compare_images(const Image& image, const Image& reference);

struct SweepRow {
    StructureKind structure = StructureKind::cyl_bvh;
    // Rendered with coherent location (RenderSettings::coherent): the sweep renders each structure
    // both ways when the archive stores cell_neighbours and the view's settings ask for coherence.
    bool coherent = false;
    Interpolation interpolation = Interpolation::kTrilinear;
    double step = 0;
    std::optional<double> gpu_seconds;  // timestamps; unset on the CPU path or without them
    double wall_seconds = 0;
    ImageError error;
    RenderStats stats;
    // Rays the driver stopped early (lavapipe's loop limit, RenderTotals): their pixels are
    // incomplete, so the row's error is larger than the sampling alone explains.
    std::uint64_t rays_cut_short = 0;
    bool pareto = false;
};

struct SweepReference {
    Interpolation interpolation = Interpolation::kTrilinear;
    double wall_seconds = 0;
    RenderStats stats;
    // This reference image against the first reference's (unset for the first): how far apart
    // the interpolations are, e.g. a cell field piecewise constant and averaged to the vertices.
    std::optional<ImageError> versus_first;
};

struct SweepReport {
    std::string archive;          // as named on the command line
    std::string device;           // where the swept renders ran
    std::string field;
    std::uint32_t frame = 0;
    std::pair<double, double> range{0, 1};
    Camera camera;
    std::uint32_t width = 0, height = 0;
    double opacity_step = 0;      // the opacity normalisation length of every render
    double reference_step = 0;    // the reference renders' sampling distance
    StructureKind reference_structure = StructureKind::cyl_bvh;
    std::string reference_device;
    std::vector<SweepReference> references;  // one per interpolation
    std::vector<SweepRow> rows;   // by structure, interpolation, then coarse to fine
    // The time the Pareto front and plot use: GPU timestamps when every row has them, else wall.
    bool uses_gpu_seconds = false;
};

// Validates the whole configuration before rendering anything (InputError naming the option:
// "--steps", "--reference-step", or the archive for a structure it does not hold).
SweepReport run_sweep(const SceneArchive& archive, const SweepConfig& config);

// The time a row counts for on the front: gpu_seconds when `report.uses_gpu_seconds`.
double sweep_time(const SweepReport& report, const SweepRow& row);

// RMSEs closer than this, relative to the larger, count as equal on the Pareto front. The
// structures locate the same cells, so at one step their images differ only where a sample sits
// on a shared face or in float32 rounding: RMSEs some 1e-11 apart, which must not let a render
// five times slower onto the front.
inline constexpr double kRmseTieTolerance = 1e-6;

// Sets each row's pareto flag: no other row is at most as slow and at most as wrong, and
// strictly better in one of the two (errors compared with kRmseTieTolerance).
void mark_pareto_front(SweepReport& report);

nlohmann::json to_json(const SweepReport& report);  // schemas/sweep-report.schema.json
std::string to_csv(const SweepReport& report);      // one header line, one line per row
std::string to_text(const SweepReport& report);     // the table cylacc-render prints
std::string to_svg(const SweepReport& report);      // RMSE against time, log-log

}  // namespace cylacc
