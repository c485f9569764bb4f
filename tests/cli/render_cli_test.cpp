#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <png.h>

#include <cmath>
#include <fstream>
#include <vector>

#include "tests/cli/run_tool.h"

using namespace cylacc::test;

namespace {

// One small rotor archive with every structure and two frames, baked once for the file.
const std::filesystem::path& small_archive() {
    static TempDir dir;
    static const std::filesystem::path path = [] {
        const auto p = dir / "rotor.cylacc";
        const auto run = run_tool(kBake, "synthetic:rotor:0.002 --frames 0,5 --quiet -o " + shell_quote(p));
        INFO(run.err);
        REQUIRE(run.exit_code == 0);
        return p;
    }();
    return path;
}

nlohmann::json render_json(const TempDir& dir, const std::string& options) {
    const auto json = dir / "report.json";
    const auto run = run_tool(kRender, shell_quote(small_archive()) + " -o " + shell_quote(dir / "out.exr") +
                                           " --json " + shell_quote(json) + " " + options);
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    return nlohmann::json::parse(slurp(json));
}
}  // namespace

TEST_CASE("cylacc-render writes EXR, PNG and a JSON report on lavapipe with the validation layer silent") {
    TempDir dir;
    const auto run = run_tool(kRender, shell_quote(small_archive()) + " -o " + shell_quote(dir / "a.exr") + " --png " +
                                           shell_quote(dir / "a.png") + " --json " + shell_quote(dir / "a.json") +
                                           " --size 48x32 --validation --stats");
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    CHECK(run.out.find("cells tested") != std::string::npos);
    const std::string exr = slurp(dir / "a.exr");
    REQUIRE(exr.size() > 4);
    CHECK(static_cast<unsigned char>(exr[0]) == 0x76);  // OpenEXR magic 76 2f 31 01
    CHECK(static_cast<unsigned char>(exr[1]) == 0x2f);
    CHECK(slurp(dir / "a.png").substr(1, 3) == "PNG");
    const auto j = nlohmann::json::parse(slurp(dir / "a.json"));
    CHECK(j["structure"] == "cyl-bvh");
    CHECK(j["size"] == nlohmann::json::array({48, 32}));
    CHECK(j["validation_messages"] == 0);
    CHECK(j["counters"]["samples"].get<std::uint64_t>() > 0);
    CHECK(j["device"].get<std::string>().find("llvmpipe") != std::string::npos);
    CHECK(j["load"].get<std::string>().find("imported") != std::string::npos);
}

TEST_CASE("cylacc-render GPU and CPU reference agree on the work of the same view") {
    TempDir dir;
    for (const char* structure : {"cart-grid", "cyl-grid", "cart-bvh", "cyl-bvh"}) {
        INFO(structure);
        const std::string options = std::string("--size 24x24 --no-early-termination --structure ") + structure;
        const auto gpu = render_json(dir, options);
        const auto cpu = render_json(dir, options + " --device cpu");
        CHECK(gpu["structure"] == structure);
        CHECK(cpu["device"].get<std::string>().rfind("cpu", 0) == 0);
        CHECK(gpu["counters"]["rays_hit"] == cpu["counters"]["rays_hit"]);
        // Sample positions are float on the GPU and double on the CPU: the counts may differ by
        // the odd sample at a ray's exit, never more than one per ray.
        const double g = gpu["counters"]["samples"].get<double>(), c = cpu["counters"]["samples"].get<double>();
        CHECK(std::abs(g - c) <= cpu["counters"]["rays_hit"].get<double>());
        const double gf = gpu["counters"]["samples_found"].get<double>(), cf = cpu["counters"]["samples_found"].get<double>();
        CHECK(std::abs(gf - cf) <= 0.01 * cf + 2);
    }
}

TEST_CASE("cylacc-render names what the archive lacks") {
    TempDir dir;
    const std::string base = shell_quote(small_archive()) + " -o " + shell_quote(dir / "x.exr") + " --size 8x8 ";
    const auto field = run_tool(kRender, base + "--field temperature");
    CHECK(field.exit_code == 1);
    CHECK(field.err.find("no field 'temperature'; it has pressure, velocity") != std::string::npos);
    const auto frame = run_tool(kRender, base + "--frame 3");
    CHECK(frame.exit_code == 1);
    CHECK(frame.err.find("stored frames: 0,5") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "x.exr"));

    const auto only = dir / "bvh.cylacc";
    REQUIRE(run_tool(kBake, "synthetic:rotor:0.002 --structures cyl-bvh --fields pressure --frames 0 --quiet -o " +
                                shell_quote(only)).exit_code == 0);
    const auto missing = run_tool(kRender, shell_quote(only) + " -o " + shell_quote(dir / "x.exr") + " --structure cart-grid");
    CHECK(missing.exit_code == 1);
    CHECK(missing.err.find("holds no cart-grid; it holds cyl-bvh") != std::string::npos);
}

TEST_CASE("cylacc-render rejects impossible options before rendering") {
    TempDir dir;
    const std::string base = shell_quote(small_archive()) + " -o " + shell_quote(dir / "x.exr") + " ";
    const std::string malformed_paraview =
        "--tf " + shell_quote(std::filesystem::path(CYLACC_SOURCE_DIR) / "tests/render/data/paraview_bad_rgbpoints.json");
    for (const std::string bad : {"--step 0", "--step -1", "--step nan", "--size 0x10", "--size 100000x10", "--size 10",
                                  "--range 5,1", "--device fpga", "--structure octree", "--interpolation cubic",
                                  "--camera azimuth=abc", "--tf nosuchmap", "--opacity spiky", malformed_paraview.c_str()}) {
        const auto run = run_tool(kRender, base + bad);
        INFO(bad << ": " << run.err);
        CHECK(run.exit_code == 1);
        CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
        CHECK_FALSE(std::filesystem::exists(dir / "x.exr"));
    }
    CHECK(run_tool(kRender, shell_quote(small_archive())).exit_code == 2);  // no -o
    const auto garbage = dir / "garbage.cylacc";
    std::ofstream(garbage) << "not an archive";
    const auto run = run_tool(kRender, shell_quote(garbage) + " -o " + shell_quote(dir / "x.exr"));
    CHECK(run.exit_code == 1);
    CHECK(run.err.find(garbage.string()) != std::string::npos);
}

TEST_CASE("cylacc-render renders with a ParaView colour map export and an opacity preset") {
    TempDir dir;
    const std::string paraview = (std::filesystem::path(CYLACC_SOURCE_DIR) / "tests/render/data/paraview_cool_to_warm.json").string();
    const auto run = run_tool(kRender, shell_quote(small_archive()) + " -o " + shell_quote(dir / "x.exr") +
                                           " --size 16x16 --opacity bands --tf " + shell_quote(paraview));
    INFO(run.err);
    CHECK(run.exit_code == 0);
    CHECK(std::filesystem::exists(dir / "x.exr"));
}

TEST_CASE("cylacc-render --turntable and --frame A-B render numbered images, each timed in the JSON report") {
    TempDir dir;
    const auto run = run_tool(kRender, shell_quote(small_archive()) + " -o " + shell_quote(dir / "t.exr") + " --png " +
                                           shell_quote(dir / "t.png") + " --size 8x8 --turntable 3 --json " +
                                           shell_quote(dir / "t.json"));
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    for (const char* name : {"t_0000.exr", "t_0001.exr", "t_0002.exr", "t_0000.png", "t_0002.png"})
        CHECK(std::filesystem::exists(dir / name));
    CHECK_FALSE(std::filesystem::exists(dir / "t.exr"));
    const nlohmann::json report = nlohmann::json::parse(std::ifstream(dir / "t.json"));
    REQUIRE(report["images"].size() == 3);
    CHECK(report["image_count"] == 3);
    for (const nlohmann::json& image : report["images"]) CHECK(image["wall_seconds"].get<double>() > 0);
    // The views turn about the axis: the eyes differ, their heights only by each view's own fit to
    // the (not quite axisymmetric) rotor.
    CHECK(report["images"][0]["camera"]["eye"][0] != report["images"][1]["camera"]["eye"][0]);
    CHECK(report["images"][0]["camera"]["eye"][2].get<double>() ==
          Approx(report["images"][1]["camera"]["eye"][2].get<double>()).epsilon(0.02));
    // A frame range runs backwards, or names a frame the archive lacks: one line, exit 1.
    for (const char* frames : {"5-0", "0-3"}) {
        const auto bad = run_tool(kRender, shell_quote(small_archive()) + " -o " + shell_quote(dir / "f.exr") +
                                               " --size 8x8 --frame " + frames);
        CHECK(bad.exit_code == 1);
        CHECK(std::count(bad.err.begin(), bad.err.end(), '\n') == 1);
    }
    const auto frames = run_tool(kRender, shell_quote(small_archive()) + " -o " + shell_quote(dir / "f.exr") +
                                              " --size 8x8 --frame 5-5");
    CHECK(frames.exit_code == 0);
    CHECK(std::filesystem::exists(dir / "f.exr"));  // one image: no number
}

// A PNG read back with libpng: its size and RGB bytes.
struct Png {
    std::uint32_t width = 0, height = 0;
    std::vector<std::uint8_t> rgb;
};
Png read_png(const std::filesystem::path& path) {
    png_image png{};
    png.version = PNG_IMAGE_VERSION;
    REQUIRE(png_image_begin_read_from_file(&png, path.c_str()));
    png.format = PNG_FORMAT_RGB;
    Png out{png.width, png.height, std::vector<std::uint8_t>(PNG_IMAGE_SIZE(png))};
    REQUIRE(png_image_finish_read(&png, nullptr, out.rgb.data(), 0, nullptr));
    return out;
}

TEST_CASE("cylacc-render's PNG has the legend below the picture, and --no-legend the picture alone") {
    TempDir dir;
    const std::string base = shell_quote(small_archive()) + " -o " + shell_quote(dir / "x.exr") + " --size 128x96 ";
    const auto with = run_tool(kRender, base + "--png " + shell_quote(dir / "legend.png") + " --frame 5 --json " +
                                            shell_quote(dir / "legend.json"));
    INFO(with.err);
    REQUIRE(with.exit_code == 0);
    // The synthetic pump's frames have times, which the legend shows and the report gives.
    CHECK(nlohmann::json::parse(slurp(dir / "legend.json"))["time"].get<double>() > 0);
    const auto without = run_tool(kRender, base + "--png " + shell_quote(dir / "plain.png") + " --frame 5 --no-legend");
    REQUIRE(without.exit_code == 0);
    const Png legend = read_png(dir / "legend.png"), plain = read_png(dir / "plain.png");
    CHECK(plain.width == 128);
    CHECK(plain.height == 96);
    CHECK(legend.width == 128);
    CHECK(legend.height > 96);
    // The picture's rows are the plain preview's, byte for byte; the band below is not empty.
    REQUIRE(legend.rgb.size() > plain.rgb.size());
    CHECK(std::equal(plain.rgb.begin(), plain.rgb.end(), legend.rgb.begin()));
    CHECK(std::count(legend.rgb.begin() + std::ptrdiff_t(plain.rgb.size()), legend.rgb.end(), 0) <
          std::ptrdiff_t(legend.rgb.size() - plain.rgb.size()) * 9 / 10);

    // A missing font, and legend options without a PNG: one line, exit 1 or 2, nothing written.
    const auto no_font = run_tool(kRender, base + "--png " + shell_quote(dir / "f.png") + " --font /nonexistent/Font.ttf");
    CHECK(no_font.exit_code == 1);
    CHECK(no_font.err.find("/nonexistent/Font.ttf") != std::string::npos);
    CHECK(std::count(no_font.err.begin(), no_font.err.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(dir / "f.png"));
    CHECK(run_tool(kRender, base + "--legend").exit_code == 2);
    CHECK(run_tool(kRender, base + "--png " + shell_quote(dir / "g.png") + " --legend --no-legend").exit_code == 2);
}

TEST_CASE("cylacc-render handles the hard views") {
    TempDir dir;
    for (const char* camera : {"azimuth=0:elevation=90", "azimuth=0:elevation=-90",  // along the axis
                               "eye=0.3,0,0:target=-0.3,0,0",                       // through the axis
                               "eye=0.12,0.01,0.1:target=-0.1,0,0.1",               // inside the volume
                               "eye=0.5,0,0.1:target=0,0,0.1",                      // grazing the seam plane
                               "eye=5,5,5:target=10,10,10"}) {                      // looking away
        INFO(camera);
        const auto j = render_json(dir, std::string("--size 16x16 --camera ") + camera);
        CHECK(j["counters"]["rays"] == 256);
        CHECK(j["counters"]["rays_cut_short"] == 0);
    }
    const auto away = render_json(dir, "--size 16x16 --camera eye=5,5,5:target=10,10,10");
    CHECK(away["counters"]["samples"] == 0);
}

TEST_CASE("cylacc-render --json conforms to schemas/render-report.schema.json, on the GPU and the CPU") {
    TempDir dir;
    for (const char* device : {"gpu", "cpu"}) {
        INFO(device);
        const auto report = dir / (std::string(device) + ".json");
        REQUIRE(run_tool(kRender, shell_quote(small_archive()) + " -o " + shell_quote(dir / "x.exr") + " --size 8x8 --device " +
                                      device + " --json " + shell_quote(report)).exit_code == 0);
        const auto check = schema_check("render-report.schema.json", report);
        INFO(check.err);
        CHECK(check.exit_code == 0);
    }
    // Not vacuous: a report without its counters is rejected.
    auto broken = nlohmann::json::parse(slurp(dir / "gpu.json"));
    broken.erase("counters");
    std::ofstream(dir / "broken.json") << broken.dump();
    CHECK(schema_check("render-report.schema.json", dir / "broken.json").exit_code != 0);
}

TEST_CASE("cylacc-render walks the archive's cell neighbours unless told not to, with the same image") {
    TempDir dir;
    for (const char* device : {"gpu", "cpu"}) {
        INFO(device);
        const std::string options = std::string("--size 32x32 --structure cyl-grid --device ") + device;
        const auto walked = render_json(dir, options);
        const auto plain = render_json(dir, options + " --no-coherence");
        CHECK(walked["coherent"] == true);
        CHECK(plain["coherent"] == false);
        CHECK(walked["counters"]["hint_hits"].get<std::uint64_t>() > 0);
        CHECK(plain["counters"]["hint_hits"] == 0);
        CHECK(walked["counters"]["samples_found"] == plain["counters"]["samples_found"]);
        CHECK(walked["counters"]["cells_tested"].get<std::uint64_t>() < plain["counters"]["cells_tested"].get<std::uint64_t>());
    }
    // --stats says what the walk did.
    const auto run = run_tool(kRender, shell_quote(small_archive()) + " -o " + shell_quote(dir / "s.exr") +
                                           " --size 16x16 --stats");
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    CHECK(run.out.find("samples in their hint cell") != std::string::npos);
}

TEST_CASE("cylacc-render --compare measures the image against an earlier render and refuses a bad reference") {
    TempDir dir;
    const std::string base = shell_quote(small_archive()) + " --size 32x24 --structure cyl-grid --device cpu";
    REQUIRE(run_tool(kRender, base + " -o " + shell_quote(dir / "ref.exr")).exit_code == 0);
    const auto compare = [&](const std::string& options) {
        const auto json = dir / "c.json";
        const auto run = run_tool(kRender, options + " -o " + shell_quote(dir / "new.exr") + " --json " + shell_quote(json) +
                                               " --compare " + shell_quote(dir / "ref.exr"));
        INFO(run.err);
        REQUIRE(run.exit_code == 0);
        const auto schema = schema_check("render-report.schema.json", json);
        INFO(schema.err);
        CHECK(schema.exit_code == 0);
        return std::pair{run.out, nlohmann::json::parse(slurp(json))["compare"]};
    };
    // The same render again: identical.
    const auto [same_out, same] = compare(base);
    CHECK(same["rmse"] == 0.0);
    CHECK(same["psnr"].is_null());
    CHECK(same_out.find("identical") != std::string::npos);
    // Twice the sampling distance: a measurable difference, which the JSON and the line agree on.
    const auto [coarse_out, coarse] = compare(base + " --step 0.004");
    CHECK(coarse["rmse"].get<double>() > 0.0);
    CHECK(coarse["max_error"].get<double>() >= coarse["rmse"].get<double>());
    CHECK(coarse["psnr"].get<double>() > 0.0);
    CHECK(coarse_out.find("RMSE") != std::string::npos);

    // A reference of another size, a file that is not OpenEXR, a missing one: one line naming it, exit 1.
    const auto refused = [&](const std::string& options, const std::filesystem::path& ref, const std::string& problem) {
        const auto run = run_tool(kRender, options + " -o " + shell_quote(dir / "bad.exr") + " --compare " + shell_quote(ref));
        CHECK(run.exit_code == 1);
        CHECK(run.err.find(ref.string()) != std::string::npos);
        CHECK(run.err.find(problem) != std::string::npos);
        CHECK_FALSE(std::filesystem::exists(dir / "bad.exr"));
    };
    refused(shell_quote(small_archive()) + " --size 16x16 --device cpu", dir / "ref.exr", "is 32x24, the render 16x16");
    std::ofstream(dir / "text.exr") << "not an image";
    refused(base, dir / "text.exr", "reading OpenEXR failed");
    refused(base, dir / "none.exr", "no such file");
    // With --sweep it is a wrong command line.
    CHECK(run_tool(kRender, shell_quote(small_archive()) + " --sweep --compare " + shell_quote(dir / "ref.exr")).exit_code == 2);
}
