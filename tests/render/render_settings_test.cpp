// Pins runtime/render/render_settings.*: the one check of the settings every renderer takes, naming
// cylacc-render's option, and the defaults a render resolves its zeros to.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "format/common/error.h"
#include "runtime/render/render_settings.h"

namespace cylacc {
namespace {

// The subject of the InputError `settings` is rejected with; empty when it is accepted.
std::string rejected_for(const RenderSettings& settings) {
    try {
        check_render_settings(settings);
    } catch (const InputError& e) {
        return e.subject();
    }
    return "";
}

TEST_CASE("render settings: the defaults and the largest image pass the check") {
    RenderSettings s;
    CHECK(s.width == kDefaultImageSide);
    CHECK(s.height == kDefaultImageSide);
    CHECK(rejected_for(s).empty());
    s.width = s.height = kMaxImageSide;
    s.max_samples_per_ray = kMaxSampleIndex;
    s.termination_alpha = 2.0;
    CHECK(rejected_for(s).empty());
}

TEST_CASE("render settings: each unusable setting is rejected naming its option") {
    const auto with = [](auto change) {
        RenderSettings s;
        change(s);
        return rejected_for(s);
    };
    CHECK(with([](RenderSettings& s) { s.width = 0; }) == "--size");
    CHECK(with([](RenderSettings& s) { s.height = kMaxImageSide + 1; }) == "--size");
    CHECK(with([](RenderSettings& s) { s.step = -1; }) == "--step");
    CHECK(with([](RenderSettings& s) { s.step = std::nan(""); }) == "--step");
    CHECK(with([](RenderSettings& s) { s.step = std::numeric_limits<double>::infinity(); }) == "--step");
    CHECK(with([](RenderSettings& s) { s.reference_step = -0.5; }) == "--reference-step");
    CHECK(with([](RenderSettings& s) { s.termination_alpha = 0; }) == "render settings");
    CHECK(with([](RenderSettings& s) { s.max_samples_per_ray = 0; }) == "render settings");
    CHECK(with([](RenderSettings& s) { s.max_samples_per_ray = kMaxSampleIndex + 1; }) == "render settings");
}

TEST_CASE("render settings: zero steps resolve to the part's diagonal / 512, given ones are kept") {
    const AabbD part{{0, 0, 0}, {3, 4, 12}};  // diagonal 13
    const SampleSpacing defaults = sample_spacing(RenderSettings{}, part);
    CHECK(defaults.step == 13.0 / kDefaultSamplesPerDiagonal);
    CHECK(defaults.reference_step == defaults.step);
    RenderSettings s;
    s.step = 0.25;
    s.reference_step = 0.125;
    const SampleSpacing given = sample_spacing(s, part);
    CHECK(given.step == 0.25);
    CHECK(given.reference_step == 0.125);
    CHECK(default_step_for(AabbD{{1, 1, 1}, {1, 1, 1}}) == 1.0);  // an empty part still samples
}

}  // namespace
}  // namespace cylacc
