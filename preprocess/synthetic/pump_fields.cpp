#include "preprocess/synthetic/pump_fields.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <memory>
#include <span>

#include "format/common/error.h"
#include "format/common/parallel.h"
#include "preprocess/synthetic/pump_dimensions.h"

namespace cylacc {
namespace {

constexpr double kDensity = 998.0;          // water, kg/m³
constexpr double kBasePressure = 1.0e5;     // Pa at the eye
constexpr double kInletAxialSpeed = 3.5;    // m/s
constexpr double kWakeSharpness = 3.0;      // larger: narrower wake lobes

struct VertexState {
    PumpPart part;
    PumpConfig settings;
    unsigned threads = 1;
    std::vector<float> r, theta, z, wall;
};

// 1 on a wake's centre line, falling to exp(-2κ) between two wakes.
double wake(double phase) {
    return std::exp(kWakeSharpness * (std::cos(pump::kRotorBlades * phase) - 1.0));
}

// Pressure and velocity at one vertex for rotor angle alpha.
void evaluate(const VertexState& s, std::size_t v, double alpha, double tip_speed, float& pressure, float& speed) {
    const double r = s.r[v], theta = s.theta[v], z = s.z[v], wall = s.wall[v];
    const double head = kDensity * tip_speed * tip_speed;  // ρU², the pressure scale
    double p = 0, u = 0;
    switch (s.part) {
    case PumpPart::rotor:
    case PumpPart::rotor_passage: {
        const double rn = r / pump::kBladeTrailRadius;
        const double w = wake(theta - alpha - pump::rotor_camber(r, 0.5));
        p = kBasePressure + head * (0.45 * rn * rn - 0.08 * rn * rn * w);
        u = tip_speed * (0.2 + 0.8 * std::pow(rn, 1.2)) * (1 - 0.35 * w) * wall;
        break;
    }
    case PumpPart::diffuser:
    case PumpPart::diffuser_passage: {
        const double ratio = pump::kBladeTrailRadius / r;
        const double fade = std::exp(-(r - pump::kBladeTrailRadius) / 0.04);
        const double w = fade * wake(theta - alpha - pump::rotor_camber(r, 0.5));
        p = kBasePressure + head * (0.45 + 0.35 * (1 - ratio * ratio) - 0.08 * w);
        u = tip_speed * ratio * (1 - 0.35 * w) * wall;
        break;
    }
    case PumpPart::inlet: {
        const double t = std::clamp((z - pump::kInletBottom) / pump::kInletLength, 0.0, 1.0);
        const double rn = r / pump::kInletRadiusBottom;
        const double fade = std::exp(-t / 0.15);  // the blades are felt just above the eye
        const double w = fade * wake(theta - alpha);
        const double axial_head = kDensity * kInletAxialSpeed * kInletAxialSpeed;
        p = kBasePressure + axial_head * (2.0 * t + 0.6 * rn * rn) - 0.004 * head * w;
        const double axial = kInletAxialSpeed * (1.0 + 0.25 * (1 - t)) * wall;
        const double swirl = 0.1 * tip_speed * rn * fade * (1 + 0.3 * w) * wall;
        u = std::hypot(axial, swirl);
        break;
    }
    }
    pressure = static_cast<float>(p);
    speed = static_cast<float>(u);
}

Field make_field(std::shared_ptr<const VertexState> state, bool pressure) {
    Field f;
    f.name = pressure ? "pressure" : "velocity";
    f.frame_count = state->settings.frame_count;
    f.read = [state, pressure](std::size_t frame, std::span<float> out) {
        const VertexState& s = *state;
        if (frame >= s.settings.frame_count)
            throw InputError("synthetic:" + std::string(pump_part_name(s.part)),
                             "frame " + std::to_string(frame) + " asked of " + std::to_string(s.settings.frame_count));
        assert(out.size() == s.r.size());
        const double alpha = pump_rotor_angle(frame, s.settings);
        const double tip_speed = s.settings.rpm * 2 * pump::kPi / 60 * pump::kBladeTrailRadius;
        parallel_slices(out.size(), s.threads, [&](std::size_t begin, std::size_t end, unsigned) {
            for (std::size_t v = begin; v < end; ++v) {
                float p = 0, u = 0;
                evaluate(s, v, alpha, tip_speed, p, u);
                out[v] = pressure ? p : u;
            }
        });
    };
    return f;
}

}  // namespace

double pump_rotor_angle(std::size_t frame, const PumpConfig& settings) {
    return 2 * pump::kPi * settings.revolutions * static_cast<double>(frame) /
           static_cast<double>(settings.frame_count);
}

std::vector<Field> make_pump_fields(PumpPart part, const std::vector<Vec3d>& vertices, const std::vector<float>& wall,
                                    const PumpConfig& settings, unsigned threads) {
    assert(wall.size() == vertices.size());
    auto state = std::make_shared<VertexState>();
    state->part = part;
    state->settings = settings;
    state->threads = threads;
    state->wall = wall;
    const std::size_t n = vertices.size();
    state->r.resize(n);
    state->theta.resize(n);
    state->z.resize(n);
    parallel_slices(n, threads, [&](std::size_t begin, std::size_t end, unsigned) {
        for (std::size_t v = begin; v < end; ++v) {
            const Vec3d p = vertices[v];
            state->r[v] = static_cast<float>(std::hypot(p.x, p.y));
            state->theta[v] = static_cast<float>(std::atan2(p.y, p.x));
            state->z[v] = static_cast<float>(p.z);
        }
    });
    std::shared_ptr<const VertexState> shared = state;
    return {make_field(shared, true), make_field(shared, false)};
}

}  // namespace cylacc
