// cylacc-render --sweep as a user runs it: the table, CSV, JSON (checked against its schema with
// the project's Python jsonschema) and SVG (parsed as XML) it writes, what they say about error
// and time, and clean failures on bad options.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "runtime/render/render_sweep.h"
#include "tests/cli/run_tool.h"

using namespace cylacc::test;

namespace {

// A small rotor with two of the four structures, baked once for the file.
const std::filesystem::path& small_archive() {
    static TempDir dir;
    static const std::filesystem::path path = [] {
        const auto p = dir / "rotor.cylacc";
        const auto run = run_tool(kBake, "synthetic:rotor:0.002 --frames 0 --structures cyl-bvh,cart-grid --quiet -o " +
                                             shell_quote(p));
        INFO(run.err);
        REQUIRE(run.exit_code == 0);
        return p;
    }();
    return path;
}

// The rotor at this scale is about 0.54 across, so its default step (a 512th) is about 0.001:
// these three go from four times coarser to the default.
const char* const kSteps = "0.004,0.002,0.001";

struct Sweep {
    TempDir dir;
    cylacc::test::ToolRun run;
    nlohmann::json report;
};

// One GPU sweep over both structures, run once for the file.
const Sweep& small_sweep() {
    static Sweep sweep;
    static const bool done = [] {
        sweep.run = run_tool(kRender, shell_quote(small_archive()) + " --sweep --size 24x24 --steps " + kSteps +
                                          " --out-dir " + shell_quote(sweep.dir / "out"));
        INFO(sweep.run.err);
        REQUIRE(sweep.run.exit_code == 0);
        sweep.report = nlohmann::json::parse(slurp(sweep.dir / "out/sweep.json"));
        return true;
    }();
    (void)done;
    return sweep;
}

std::vector<std::string> split(const std::string& text, char separator) {
    std::vector<std::string> out;
    std::stringstream s(text);
    for (std::string item; std::getline(s, item, separator);) out.push_back(item);
    return out;
}

double row_time(const nlohmann::json& report, const nlohmann::json& row) {
    return row[report["time"].get<std::string>()].get<double>();
}
}  // namespace

TEST_CASE("cylacc-render --sweep writes a table, CSV, JSON and SVG that list the same renders") {
    const Sweep& s = small_sweep();
    const nlohmann::json& rows = s.report["rows"];
    REQUIRE(rows.size() == 12);  // two structures × with and without coherence × three steps × trilinear
    CHECK(s.report["size"] == nlohmann::json::array({24, 24}));
    CHECK(s.report["device"].get<std::string>().find("llvmpipe") != std::string::npos);
    CHECK(s.report["reference"]["device"].get<std::string>().rfind("cpu", 0) == 0);
    CHECK(s.report["reference"]["step"].get<double>() == Approx(0.001 / 4));  // finest / 4 by default
    CHECK(s.report["time"] == "gpu_seconds");
    CHECK(s.run.out.find("reference    step 0.00025") != std::string::npos);

    const std::vector<std::string> lines = split(slurp(s.dir / "out/sweep.csv"), '\n');
    REQUIRE(lines.size() == rows.size() + 1);
    const std::vector<std::string> header = split(lines[0], ',');
    CHECK(header.front() == "structure");
    CHECK(header.back() == "pareto");
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const std::vector<std::string> cells = split(lines[i + 1], ',');
        REQUIRE(cells.size() == header.size());
        for (std::size_t c = 0; c < header.size(); ++c) {
            INFO(lines[i + 1] << " column " << header[c]);
            const nlohmann::json& v = rows[i][header[c]];
            if (v.is_string()) CHECK(cells[c] == v.get<std::string>());
            else if (v.is_boolean()) CHECK(cells[c] == (v.get<bool>() ? "true" : "false"));
            else if (v.is_null()) CHECK(cells[c].empty());
            else CHECK(std::stod(cells[c]) == Approx(v.get<double>()).epsilon(1e-6));
        }
        // Every row is one line of the table, its structure first.
        CHECK(s.run.out.find(rows[i]["structure"].get<std::string>()) != std::string::npos);
    }
    std::set<std::string> structures;
    std::size_t coherent = 0;
    for (const auto& r : rows) {
        structures.insert(r["structure"].get<std::string>());
        coherent += r["coherent"].get<bool>() ? 1 : 0;
        CHECK((r["hint_hits"].get<std::uint64_t>() > 0) == r["coherent"].get<bool>());
        CHECK(r["gpu_seconds"].get<double>() > 0);
        CHECK(r["max_error"].get<double>() >= r["rmse"].get<double>());
        CHECK(r["psnr"].get<double>() == Approx(-20 * std::log10(r["rmse"].get<double>())));
        CHECK(r["samples"].get<std::uint64_t>() > 0);
    }
    CHECK(structures == std::set<std::string>{"cyl-bvh", "cart-grid"});
    CHECK(coherent == 6);
    CHECK(s.run.out.find("cyl-bvh+walk") != std::string::npos);
}

TEST_CASE("cylacc-render --sweep JSON conforms to schemas/sweep-report.schema.json") {
    const Sweep& s = small_sweep();
    const auto check = [](const std::filesystem::path& report) { return schema_check("sweep-report.schema.json", report); };
    const auto good = check(s.dir / "out/sweep.json");
    INFO(good.err);
    CHECK(good.exit_code == 0);
    // The schema is not vacuous: a row without its error is rejected.
    nlohmann::json bad = s.report;
    bad["rows"][0].erase("rmse");
    TempDir dir;
    std::ofstream(dir / "bad.json") << bad.dump();
    CHECK(check(dir / "bad.json").exit_code != 0);
}

TEST_CASE("cylacc-render --sweep error falls as the step shrinks, alike for every structure") {
    const nlohmann::json& rows = small_sweep().report["rows"];
    // structure, "+walk" for the coherent renders: (step, rmse)
    std::map<std::string, std::vector<std::pair<double, double>>> curves;
    for (const auto& r : rows)
        curves[r["structure"].get<std::string>() + (r["coherent"].get<bool>() ? "+walk" : "")].push_back(
            {r["step"].get<double>(), r["rmse"].get<double>()});
    CHECK(curves.size() == 4);
    for (auto& [structure, points] : curves) {
        INFO(structure);
        REQUIRE(points.size() == 3);
        std::sort(points.begin(), points.end(), std::greater<>());  // coarse to fine
        for (std::size_t i = 1; i < points.size(); ++i) CHECK(points[i].second < points[i - 1].second);
    }
    // Point location is exact whatever the structure, so at one step the images, and hence their
    // errors against the one reference, are all but equal.
    for (std::size_t i = 0; i < 3; ++i) {
        CHECK(curves["cart-grid"][i].second == Approx(curves["cyl-bvh"][i].second).epsilon(0.01));
        CHECK(curves["cyl-bvh+walk"][i].second == Approx(curves["cyl-bvh"][i].second).epsilon(0.01));
    }
}

TEST_CASE("cylacc-render --sweep marks exactly the non-dominated renders as the Pareto front") {
    const nlohmann::json& report = small_sweep().report;
    const nlohmann::json& rows = report["rows"];
    std::size_t on_front = 0;
    for (const auto& r : rows) {
        const double t = row_time(report, r), e = r["rmse"].get<double>();
        bool dominated = false;
        for (const auto& o : rows) {
            const double ot = row_time(report, o), oe = o["rmse"].get<double>();
            // Errors closer than the tie tolerance are equal (runtime/render/render_sweep.h says why).
            const bool tie = std::abs(oe - e) <= cylacc::kRmseTieTolerance * std::max(oe, e);
            const bool no_worse = tie || oe < e, better = !tie && oe < e;
            dominated = dominated || (ot <= t && no_worse && (ot < t || better));
        }
        CHECK(r["pareto"].get<bool>() == !dominated);
        on_front += !dominated;
    }
    CHECK(on_front >= 1);
    // The fastest render is always on it (times in seconds from timestamps do not tie).
    const auto fastest = std::min_element(rows.begin(), rows.end(), [&](const auto& a, const auto& b) {
        return row_time(report, a) < row_time(report, b);
    });
    CHECK((*fastest)["pareto"].get<bool>());
}

TEST_CASE("cylacc-render --sweep SVG is well-formed XML with one curve per structure and labelled points") {
    const Sweep& s = small_sweep();
    const std::string python = std::filesystem::exists(kVenvPython) ? kVenvPython.string() : "python3";
    const std::string script =
        "import sys, xml.etree.ElementTree as E; r = E.parse(sys.argv[1]).getroot(); n = \"{http://www.w3.org/2000/svg}\"; "
        "assert r.tag == n + \"svg\", r.tag; "
        "print(len(r.findall(\".//\" + n + \"polyline\")), "
        "sum(1 for t in r.iter(n + \"text\") if (t.text or \"\").startswith(\"step \")))";
    const auto run = run_tool(python, "-c " + shell_quote(script) + " " + shell_quote(s.dir / "out/sweep.svg"));
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    // Four curves (two structures, each with and without coherence) and the front's line; one
    // label per step (beside its fastest render).
    CHECK(run.out == "5 3\n");
}

TEST_CASE("cylacc-render --sweep on the CPU defaults to four steps around the default, timed by wall clock") {
    TempDir dir;
    const auto run = run_tool(kRender, shell_quote(small_archive()) + " --sweep --device cpu --size 8x8 --structures cyl-bvh"
                                        " --no-coherence --json " + shell_quote(dir / "report.json") + " --out-dir " + shell_quote(dir / "out"));
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    CHECK(std::filesystem::exists(dir / "out/sweep.csv"));
    CHECK(std::filesystem::exists(dir / "out/sweep.svg"));
    CHECK(!std::filesystem::exists(dir / "out/sweep.json"));  // --json sends it elsewhere
    const auto j = nlohmann::json::parse(slurp(dir / "report.json"));
    CHECK(j["time"] == "wall_seconds");
    const double base = j["opacity_step"].get<double>();  // the default step, a 512th of the diagonal
    const nlohmann::json& rows = j["rows"];
    REQUIRE(rows.size() == 4);  // --no-coherence: the structure alone
    const double factors[] = {4, 2, 1, 0.5};
    for (std::size_t i = 0; i < 4; ++i) {
        CHECK(!rows[i]["coherent"].get<bool>());
        CHECK(rows[i]["step"].get<double>() == Approx(factors[i] * base));
        CHECK(rows[i]["gpu_seconds"].is_null());
    }
    CHECK(j["reference"]["step"].get<double>() == Approx(0.5 * base / 4));
}

TEST_CASE("cylacc-render --sweep rejects bad options with one line, exit 1, and writes nothing") {
    TempDir dir;
    const std::string archive = shell_quote(small_archive());
    const std::pair<const char*, const char*> cases[] = {
        {"--steps ''", "--steps"},
        {"--steps 0.002,,0.001", "--steps"},
        {"--steps 0.002,-0.001", "--steps"},
        {"--steps 0.002,0", "--steps"},
        {"--steps 0.002,fine", "--steps"},
        {"--steps 0.002,0.002", "--steps"},
        {"--structures ''", "--structures"},
        {"--structures cyl-grid", "holds no cyl-grid"},
        {"--structures cyl-bvh,cyl-tree", "--structures"},
        {"--interpolations cubic", "--interpolations"},
        {"--reference-step 0", "--reference-step"},
        {"--steps 0.004,0.002 --reference-step 0.003", "--reference-step"},
    };
    int n = 0;
    for (const auto& [options, mention] : cases) {
        INFO(options);
        const auto out = dir / ("out" + std::to_string(n++));
        const auto run = run_tool(kRender, archive + " --sweep --size 8x8 " + options + " --out-dir " + shell_quote(out));
        CHECK(run.exit_code == 1);
        CHECK(run.err.find(mention) != std::string::npos);
        CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
        CHECK(run.out.empty());
        CHECK(!std::filesystem::exists(out));
    }
    // Sweep options without --sweep, and single-render options with it, are usage errors.
    CHECK(run_tool(kRender, archive + " -o " + shell_quote(dir / "a.exr") + " --steps 0.001").exit_code == 2);
    CHECK(run_tool(kRender, archive + " --sweep -o " + shell_quote(dir / "a.exr")).exit_code == 2);
    CHECK(run_tool(kRender, archive + " --sweep --step 0.001").exit_code == 2);
    CHECK(!std::filesystem::exists(dir / "a.exr"));
}

// The sweep's renders go through one RenderContext; a render through a context is the render
// cylacc-render makes alone, and the context uploads a scene only when the structure changes.
TEST_CASE("cylacc-render's render context uploads each scene once and renders what a lone render does") {
    using namespace cylacc;
    const SceneArchive archive = SceneArchive::open(small_archive());
    RenderRequest request;
    request.settings.width = request.settings.height = 16;
    request.structure = StructureKind::cyl_bvh;
    const RenderOutcome alone = render_archive(archive, request);

    RenderContext context(archive, vulkan_config(request));
    CHECK(context.uploads() == 0);
    const RenderOutcome first = render_archive(context, request);
    request.settings.step = 2 * first.result.stats.frame.step;
    const RenderOutcome coarser = render_archive(context, request);
    CHECK(context.uploads() == 1);
    CHECK(first.result.image.rgba_pixels() == alone.result.image.rgba_pixels());
    CHECK(first.result.stats.frame.cells_tested == alone.result.stats.frame.cells_tested);
    CHECK(coarser.result.stats.frame.samples < first.result.stats.frame.samples);

    request.structure = StructureKind::cart_grid;
    const RenderOutcome grid = render_archive(context, request);
    CHECK(context.uploads() == 2);
    CHECK(grid.structure == StructureKind::cart_grid);
    CHECK(grid.result.stats.frame.samples == coarser.result.stats.frame.samples);

    // The CPU path needs no upload.
    request.device = RenderDevice::cpu;
    const RenderOutcome cpu = render_archive(context, request);
    CHECK(context.uploads() == 2);
    CHECK(cpu.result.device.find("cpu reference") == 0);
    CHECK(cpu.result.stats.frame.samples == grid.result.stats.frame.samples);
    CHECK(first.validation_messages == 0);
}
