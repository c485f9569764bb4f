// Pins runtime/render/transfer_function.h: the built-in maps against their published colours, the value
// mapping, the GPU table and its lookup, and the file format's good and bad inputs.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>

#include "format/common/error.h"
#include "runtime/render/transfer_function.h"

namespace cylacc {
namespace {

const std::filesystem::path kData = CYLACC_TEST_DATA_DIR;

void check_rgb(const Rgba<double>& c, double r, double g, double b, double tol) {
    CHECK(c.r == Approx(r).margin(tol));
    CHECK(c.g == Approx(g).margin(tol));
    CHECK(c.b == Approx(b).margin(tol));
}

TEST_CASE("built-in colour maps reproduce their published colours") {
    CHECK(builtin_transfer_function_names() ==
          std::vector<std::string>{"coolwarm", "grayscale", "inferno", "viridis"});
    // End points and mid points as published: matplotlib's viridis and inferno tables (entries 0,
    // 128 and 255) and Moreland's cool-warm end points and grey mid point.
    TransferFunction v = builtin_transfer_function("viridis");
    v.set_range(0, 1);
    check_rgb(v.evaluate(0), 0.267004, 0.004874, 0.329415, 1e-9);
    check_rgb(v.evaluate(1), 0.993248, 0.906157, 0.143936, 1e-9);
    check_rgb(v.evaluate(128.0 / 255.0), 0.127568, 0.566949, 0.550556, 2e-3);
    TransferFunction i = builtin_transfer_function("inferno");
    i.set_range(0, 1);
    check_rgb(i.evaluate(0), 0.001462, 0.000466, 0.013866, 1e-9);
    check_rgb(i.evaluate(1), 0.988362, 0.998364, 0.644924, 1e-9);
    check_rgb(i.evaluate(128.0 / 255.0), 0.735683, 0.215906, 0.330245, 5e-3);
    TransferFunction c = builtin_transfer_function("coolwarm");
    c.set_range(-1, 1);
    check_rgb(c.evaluate(-1), 0.230, 0.299, 0.754, 1e-3);
    check_rgb(c.evaluate(0), 0.865, 0.865, 0.865, 1e-3);
    check_rgb(c.evaluate(1), 0.706, 0.016, 0.150, 1e-3);
    TransferFunction g = builtin_transfer_function("grayscale");
    g.set_range(0, 4);
    check_rgb(g.evaluate(1), 0.25, 0.25, 0.25, 1e-12);
}

TEST_CASE("values map through the range and clamp outside it") {
    TransferFunction g = builtin_transfer_function("grayscale");
    CHECK_FALSE(g.has_range);
    g.set_range(100, 300);
    CHECK(g.evaluate(150).r == Approx(0.25));
    CHECK(g.evaluate(50).r == 0.0);
    CHECK(g.evaluate(1e9).r == 1.0);
    CHECK(g.evaluate(100).a == 0.0);
    CHECK(g.evaluate(300).a == Approx(kDefaultMaxOpacity));
    CHECK(g.evaluate(200).a == Approx(kDefaultMaxOpacity / 2));
    // A constant field gets a range around its value instead of a division by zero.
    g.set_range(7, 7);
    CHECK(g.evaluate(7).r == Approx(0.5));
    CHECK(g.hi > g.lo);
}

TEST_CASE("the GPU table samples the function and its lookup interpolates") {
    TransferFunction tf = builtin_transfer_function("viridis");
    tf.set_range(-3, 5);
    const TfTable table = sample_table(tf);
    for (std::uint32_t i = 0; i < kTfTableSize; i += 17) {
        const double value = -3 + 8.0 * i / double(kTfTableSize - 1);
        const Rgba<double> exact = tf.evaluate(value);
        CHECK(table.rgba[i][1] == Approx(exact.g).margin(1e-7));
        // Lookup at the entry's own value returns the entry, in both precisions.
        CHECK(tf_table_lookup(table, value).g == Approx(exact.g).margin(1e-6));
        CHECK(tf_table_lookup(table, static_cast<float>(value)).a == Approx(exact.a).margin(1e-6));
    }
    // Between entries of a linear map the lookup is the map itself.
    TransferFunction g = builtin_transfer_function("grayscale");
    g.set_range(0, 1);
    const TfTable gt = sample_table(g);
    for (const double v : {0.0, 0.001, 0.3337, 0.5, 0.999, 1.0})
        CHECK(tf_table_lookup(gt, v).r == Approx(v).margin(1e-6));
    CHECK(tf_table_lookup(gt, -5.0).r == 0.0);
    CHECK(tf_table_lookup(gt, 5.0).r == Approx(1.0));
    CHECK(tf_table_lookup(gt, std::nan("")).r == 0.0);
}

TEST_CASE("transfer function files: points with a range") {
    const TransferFunction tf = load_transfer_function(kData / "hot_points.json");
    REQUIRE(tf.has_range);
    CHECK(tf.lo == 250);
    CHECK(tf.hi == 400);
    const Rgba<double> mid = tf.evaluate(325);
    CHECK(mid.r == 1.0);
    CHECK(mid.g == 0.0);
    CHECK(mid.a == Approx(0.1));
    const Rgba<double> q = tf.evaluate(362.5);  // x = 0.75
    CHECK(q.g == Approx(0.5));
    CHECK(q.a == Approx(0.25));
}

TEST_CASE("transfer function files: value space with a built-in colour map") {
    const TransferFunction tf = load_transfer_function(kData / "pressure_value_space.json");
    REQUIRE(tf.has_range);
    CHECK(tf.lo == -2);
    CHECK(tf.hi == 6);
    CHECK(tf.evaluate(0).a == 0.0);
    CHECK(tf.evaluate(1).a == Approx(0.1));
    CHECK(tf.evaluate(4).a == Approx(0.4));
    check_rgb(tf.evaluate(-2), 0.230, 0.299, 0.754, 1e-3);
    check_rgb(tf.evaluate(2), 0.865, 0.865, 0.865, 1e-3);  // x = 0.5
}

TEST_CASE("transfer function files: colour and opacity lists, no range") {
    const TransferFunction tf = parse_transfer_function(
        R"({"color": [[0, 0, 0, 1], [1, 1, 0, 0]], "opacity": [[0, 0.5], [0.5, 0.5], [0.5, 0.0], [1, 0]]})", "inline");
    CHECK_FALSE(tf.has_range);
    TransferFunction r = tf;
    r.set_range(0, 10);
    CHECK(r.evaluate(2.5).r == Approx(0.25));
    CHECK(r.evaluate(2.5).a == Approx(0.5));
    CHECK(r.evaluate(7.5).a == 0.0);  // the repeated x is a step down
}

// The problem parse_transfer_function reports for `text`, checking that it names the file.
std::string problem(const std::string& text) {
    try {
        parse_transfer_function(text, "bad.json");
    } catch (const InputError& e) {
        CHECK(e.subject() == "bad.json");
        return e.problem();
    }
    FAIL("accepted: " << text);
    return std::string();
}

// The problem load_transfer_function reports for a committed file, checking that it names it.
std::string file_problem(const std::string& name) {
    try {
        load_transfer_function(kData / name);
    } catch (const InputError& e) {
        CHECK(e.subject() == (kData / name).string());
        return e.problem();
    }
    FAIL("accepted " << name);
    return std::string();
}

TEST_CASE("transfer function files: malformed input is rejected with the file named") {
    CHECK_THAT(problem("{"), Catch::Contains("not valid JSON"));
    CHECK_THAT(problem("3"), Catch::Contains("JSON object"));
    CHECK_THAT(problem(R"({"colormap": "viridis", "opcity": [[0,0],[1,1]]})"), Catch::Contains("unknown key \"opcity\""));
    CHECK_THAT(problem(R"({})"), Catch::Contains("exactly one"));
    CHECK_THAT(problem(R"({"colormap": "viridis", "color": [[0,0,0,0],[1,1,1,1]]})"), Catch::Contains("exactly one"));
    CHECK_THAT(problem(R"({"colormap": "jet"})"), Catch::Contains("unknown colormap \"jet\""));
    CHECK_THAT(problem(R"({"colormap": 3})"), Catch::Contains("must be a string"));
    CHECK_THAT(problem(R"({"color": [[0,0,0,0]]})"), Catch::Contains("at least two"));
    CHECK_THAT(problem(R"({"color": [[0,0,0],[1,1,1,1]]})"), Catch::Contains("array of 4 numbers"));
    CHECK_THAT(problem(R"({"color": [[0,0,0,"a"],[1,1,1,1]]})"), Catch::Contains("numbers only"));
    CHECK_THAT(problem(R"({"color": [[0,0,0,1.5],[1,1,1,1]]})"), Catch::Contains("in [0, 1]"));
    CHECK_THAT(problem(R"({"color": [[0,0,0,0],[1.5,1,1,1]]})"), Catch::Contains("normalized positions"));
    CHECK_THAT(problem(R"({"color": [[0.5,0,0,0],[0.5,1,1,1]]})"), Catch::Contains("must differ"));
    CHECK_THAT(problem(R"({"points": [[0,0,0,0,0],[1,1,1,1,1]], "opacity": [[0,0],[1,1]]})"),
               Catch::Contains("already holds the opacity"));
    CHECK_THAT(problem(R"({"colormap": "viridis", "range": [1, 1]})"), Catch::Contains("lo < hi"));
    CHECK_THAT(problem(R"({"colormap": "viridis", "range": [1]})"), Catch::Contains("[lo, hi]"));
    CHECK_THAT(problem(R"({"colormap": "viridis", "space": "log"})"), Catch::Contains("\"space\""));
    CHECK_THAT(problem(R"({"colormap": "viridis", "space": "value"})"), Catch::Contains("point lists"));
    CHECK_THAT(problem(R"({"color": [[0,0,0,0],[1,1,1,1]], "opacity": [[0,0],[1,-0.1]]})"),
               Catch::Contains("in [0, 1]"));
    // From a file: the path is the subject.
    CHECK_THAT(file_problem("bad_descending.json"), Catch::Contains("non-decreasing"));
}

TEST_CASE("ParaView colour map exports: the committed Cool to Warm preset loads as ParaView defines it") {
    const TransferFunction tf = load_transfer_function(kData / "paraview_cool_to_warm.json");
    CHECK_FALSE(tf.has_range);  // rescaled to the field's range, as ParaView applies a preset
    REQUIRE(tf.color.size() == 3);
    CHECK(tf.color[1] == TfColorPoint{0.5, 0.865, 0.865, 0.865});
    TransferFunction ranged = tf;
    ranged.set_range(-10.0, 30.0);
    // The ends and the midpoint are the preset's points, and between them RGB is linear.
    CHECK(ranged.evaluate(-10.0).r == Approx(0.23137254902));
    CHECK(ranged.evaluate(30.0).b == Approx(0.149019607843));
    CHECK(ranged.evaluate(0.0).g == Approx(0.5 * (0.298039215686 + 0.865)));
    CHECK(ranged.opacity == opacity_preset("ramp"));  // no "Points": the default ramp
    // The built-in coolwarm is the same map (K. Moreland's), sampled more finely.
    const TransferFunction builtin = builtin_transfer_function("coolwarm");
    CHECK(std::abs(builtin.color.front().r - tf.color.front().r) < 0.002);
    CHECK(std::abs(builtin.color.back().g - tf.color.back().g) < 0.002);

    // Opacity points (x, a, midpoint, sharpness) over their own positions; one preset object.
    const TransferFunction with_opacity = parse_transfer_function(
        R"({"Name": "x", "RGBPoints": [2, 0, 0, 0, 4, 1, 1, 1], "Points": [2, 0, 0.5, 0, 3, 0.8, 0.5, 0, 4, 0.2, 0.5, 0]})",
        "p.json");
    REQUIRE(with_opacity.opacity.size() == 3);
    CHECK(with_opacity.opacity[1] == TfOpacityPoint{0.5, 0.8});
    CHECK(with_opacity.color.back() == TfColorPoint{1.0, 1, 1, 1});
}

TEST_CASE("ParaView colour map exports: a malformed one is one clear error naming the file") {
    CHECK_THAT(file_problem("paraview_bad_rgbpoints.json"), Catch::Contains("\"RGBPoints\" must be a flat array"));
    CHECK_THAT(problem("[]"), Catch::Contains("preset list is empty"));
    CHECK_THAT(problem(R"([{"Name": "indexed", "IndexedColors": [1, 0, 0]}])"), Catch::Contains("no \"RGBPoints\""));
    CHECK_THAT(problem(R"([3])"), Catch::Contains("must be a JSON object"));
    CHECK_THAT(problem(R"({"RGBPoints": [0, 0, 0, 0, 1, 1, 1, 2]})"), Catch::Contains("in [0, 1]"));
    CHECK_THAT(problem(R"({"RGBPoints": [1, 0, 0, 0, 0, 1, 1, 1]})"), Catch::Contains("non-decreasing"));
    CHECK_THAT(problem(R"({"RGBPoints": [0, 0, 0, 0, 0, 1, 1, 1]})"), Catch::Contains("must differ"));
    CHECK_THAT(problem(R"({"RGBPoints": [0, 0, 0, "a", 1, 1, 1, 1]})"), Catch::Contains("finite number"));
    CHECK_THAT(problem(R"({"RGBPoints": [0, 0, 0, 0, 1, 1, 1, 1], "Points": [0, 2, 0.5, 0, 1, 1, 0.5, 0]})"),
               Catch::Contains("\"Points\"[1]"));
}

TEST_CASE("opacity presets: ramps, bands that peak at five values, and the extremes") {
    CHECK(opacity_preset("ramp") == std::vector<TfOpacityPoint>{{0.0, 0.0}, {1.0, kDefaultMaxOpacity}});
    TransferFunction tf = builtin_transfer_function("viridis");
    tf.set_range(0.0, 1.0);
    tf.opacity = opacity_preset("bands");
    for (const double centre : {0.1, 0.3, 0.5, 0.7, 0.9}) {
        CHECK(tf.evaluate(centre).a == Approx(0.5));
        CHECK(tf.evaluate(centre + 0.05).a == 0.0);
    }
    tf.opacity = opacity_preset("high");
    CHECK(tf.evaluate(0.5).a == 0.0);
    CHECK(tf.evaluate(1.0).a == Approx(0.25));
    tf.opacity = opacity_preset("low");
    CHECK(tf.evaluate(0.0).a == Approx(0.25));
    CHECK(tf.evaluate(0.6).a == 0.0);
    CHECK(opacity_preset("flat").front().a == opacity_preset("flat").back().a);
    try {
        opacity_preset("spiky");
        FAIL("accepted an unknown preset");
    } catch (const InputError& e) {
        CHECK(e.subject() == "--opacity");
        CHECK_THAT(e.problem(), Catch::Contains("bands"));
    }
}

TEST_CASE("the --tf option takes a built-in name or a file") {
    CHECK(transfer_function_from_option("inferno") == builtin_transfer_function("inferno"));
    CHECK(transfer_function_from_option((kData / "hot_points.json").string()).hi == 400);
    try {
        transfer_function_from_option("viridiss");
        FAIL("accepted an unknown name");
    } catch (const InputError& e) {
        CHECK(e.subject() == "--tf");
        CHECK_THAT(e.problem(), Catch::Contains("viridis"));
    }
    CHECK_THROWS_AS(builtin_transfer_function("nope"), InputError);
}

}  // namespace
}  // namespace cylacc
