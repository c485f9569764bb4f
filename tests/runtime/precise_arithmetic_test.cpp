// The shaders' arithmetic that the CPU's rounding is relied on for (the hex predicate, (r, θ),
// the grid's cell index, the periodic fold, the walk's face choice) must not be fused into
// multiply-adds by a driver: every float multiply, add, subtract and divide in those functions
// carries SPIR-V's NoContraction decoration (GLSL `precise`), no dot product is left to the
// driver's own order, and no fma is asked for. Checked on the compiled module itself, the one
// built without optimisation that keeps the functions and their names (glslc -O0), and on the
// optimised module the runtime loads: no fma, and its decorations survive. The same holds for the
// two-float variant (raycast_two_float), whose double predicate carries the _two_float names; and
// only that variant declares the Float64 capability.
#include <catch2/catch.hpp>

#include <cstdint>
#include <map>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "shaders/raycast.spv.h"
#include "shaders/raycast_reflection.spv.h"
#include "shaders/raycast_two_float.spv.h"
#include "shaders/raycast_two_float_reflection.spv.h"
#include "tests/runtime/spirv_reflection.h"

namespace {

constexpr std::uint32_t kOpCapability = 17, kCapabilityFloat64 = 10;
constexpr std::uint32_t kOpExtInst = 12, kOpName = 5, kOpFunction = 54, kOpFunctionEnd = 56, kOpDecorate = 71;
constexpr std::uint32_t kOpFAdd = 129, kOpFSub = 131, kOpFMul = 133, kOpFDiv = 136, kOpVectorTimesScalar = 142,
                        kOpDot = 148;
constexpr std::uint32_t kDecorationNoContraction = 42;
constexpr std::uint32_t kGlslStd450Fma = 50;

struct FunctionArithmetic {
    std::size_t operations = 0;             // float multiplies, adds, subtracts, divides
    std::vector<std::uint32_t> contractible;  // result ids of those without NoContraction
    std::size_t dots = 0;
};

struct ModuleArithmetic {
    std::map<std::string, FunctionArithmetic> functions;  // by name up to '('
    std::size_t no_contraction = 0;
    std::size_t fma = 0;
    bool float64 = false;  // declares the Float64 capability
};

ModuleArithmetic scan(std::span<const std::uint32_t> words) {
    ModuleArithmetic out;
    std::map<std::uint32_t, std::string> names;
    std::set<std::uint32_t> precise;
    // Decorations and names come before the functions in a module; one pass collects them.
    for (std::size_t i = 5; i < words.size();) {
        const std::uint32_t count = words[i] >> 16, op = words[i] & 0xffffu;
        if (count == 0) FAIL("a SPIR-V instruction of zero words at " << i);
        if (op == kOpName) names[words[i + 1]] = cylacc::test::spirv_detail::literal_string(&words[i + 2], count - 2);
        if (op == kOpDecorate && words[i + 2] == kDecorationNoContraction) precise.insert(words[i + 1]);
        if (op == kOpCapability && words[i + 1] == kCapabilityFloat64) out.float64 = true;
        i += count;
    }
    out.no_contraction = precise.size();
    FunctionArithmetic* current = nullptr;
    for (std::size_t i = 5; i < words.size();) {
        const std::uint32_t count = words[i] >> 16, op = words[i] & 0xffffu;
        if (op == kOpFunction) {
            std::string name = names.count(words[i + 2]) ? names[words[i + 2]] : "";
            name = name.substr(0, name.find('('));
            current = &out.functions[name];
        } else if (op == kOpFunctionEnd) {
            current = nullptr;
        } else if (op == kOpExtInst && count >= 5 && words[i + 4] == kGlslStd450Fma) {
            ++out.fma;
        } else if (current != nullptr) {
            if (op == kOpFAdd || op == kOpFSub || op == kOpFMul || op == kOpFDiv || op == kOpVectorTimesScalar) {
                ++current->operations;
                if (!precise.count(words[i + 2])) current->contractible.push_back(words[i + 2]);
            }
            if (op == kOpDot) ++current->dots;
        }
        i += count;
    }
    return out;
}

}  // namespace

// The functions whose rounding the CPU reference and the error model rely on.
const std::vector<std::string> kReliedOn = {
    "hex_dot", "hex_cross", "hex_trilinear_weights", "hex_cube_excess", "hex_outside_corner_hull", "hex_jacobian",
    "hex_newton_step", "hex_direction_estimate", "hex_locate", "interpolate_trilinear", "hex_trilinear_gradient",
    "cyl_atan_unit", "cyl_atan2", "cyl_radius", "grid_top_coord", "grid_find_leaf", "periodic_window_copy",
    "periodic_unturn", "periodic_turn", "hex_exit_face", "structure_coordinates", "copy_value",
    "mesh_interpolate_inverse_distance", "sample_point", "generate_ray", "shade_headlight", "tf_lookup",
    "composite", "intersect_ray_box"};

// The double predicate of the two-float variant, and the joins of hi and lo it is fed.
const std::vector<std::string> kReliedOnTwoFloat = {
    "hex_dot_two_float", "hex_cross_two_float", "hex_trilinear_weights_two_float", "hex_cube_excess_two_float",
    "hex_outside_corner_hull_two_float", "hex_jacobian_two_float", "hex_newton_step_two_float",
    "hex_direction_estimate_two_float", "hex_locate_two_float", "joined_point", "mesh_load_cell"};

// Returns how many of `names` the module holds; each must be all NoContraction with no dot product.
std::size_t check_precise(const ModuleArithmetic& m, const std::vector<std::string>& names) {
    std::size_t checked = 0;
    for (const std::string& name : names) {
        INFO(name);
        const auto it = m.functions.find(name);
        if (it == m.functions.end()) {
            // A function the shader does not call is not in the module: nothing to fuse there.
            continue;
        }
        ++checked;
        CHECK(it->second.contractible.empty());
        CHECK(it->second.dots == 0);
    }
    return checked;
}

TEST_CASE("gpu precise: the predicate's, (r, θ)'s, the grid's, the fold's and the walk's float arithmetic is all "
          "NoContraction, with no driver dot product and no fma") {
    const ModuleArithmetic m = scan(cylacc::shaders::raycast_reflection());
    CHECK(check_precise(m, kReliedOn) >= 18);
    CHECK(m.fma == 0);
    CHECK(m.functions.at("hex_locate").operations > 10);
    CHECK(m.functions.at("hex_jacobian").operations > 40);
}

TEST_CASE("gpu precise: the two-float variant's double predicate is all NoContraction too, and only that variant "
          "declares Float64") {
    const ModuleArithmetic m = scan(cylacc::shaders::raycast_two_float_reflection());
    CHECK(check_precise(m, kReliedOn) >= 18);
    // Every function of the double predicate the variant calls is there: it tests every cell.
    CHECK(check_precise(m, kReliedOnTwoFloat) == kReliedOnTwoFloat.size());
    CHECK(m.fma == 0);
    CHECK(m.functions.at("hex_locate_two_float").operations > 10);
    CHECK(m.functions.at("hex_jacobian_two_float").operations > 40);
    CHECK(m.float64);
    CHECK(scan(cylacc::shaders::raycast_two_float()).float64);
    CHECK(scan(cylacc::shaders::raycast_two_float()).fma == 0);
    // A device without shaderFloat64 runs every float32 archive: the plain module has no double.
    CHECK_FALSE(scan(cylacc::shaders::raycast()).float64);
    CHECK_FALSE(scan(cylacc::shaders::raycast_reflection()).float64);
}

TEST_CASE("gpu precise: the optimised ray caster the runtime loads keeps its NoContraction decorations and asks "
          "for no fma") {
    const ModuleArithmetic optimised = scan(cylacc::shaders::raycast());
    const ModuleArithmetic unoptimised = scan(cylacc::shaders::raycast_reflection());
    CHECK(optimised.fma == 0);
    CHECK(optimised.no_contraction > 0);
    // Inlining copies decorated instructions and folds some away; the decorations stay in the
    // hundreds, about as many as the unoptimised module has.
    CHECK(optimised.no_contraction * 4 > unoptimised.no_contraction);
}
