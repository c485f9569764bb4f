#version 460
// Compile check for the shared geometry sources (tests/bounds: "shaders: ... compile as GLSL").
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#include "shaders/hex_predicate.glsl"
#include "format/geometry/cell_neighbours.h"

layout(local_size_x = 1) in;
layout(std430, binding = 0) buffer Data {
    vec4 corners[8];
    vec4 point;
    vec4 result;
};

void main() {
    vec3 c[8];
    for (int i = 0; i < 8; ++i) c[i] = corners[i].xyz;
    HexLocation loc = locate_in_hex(c, point.xyz);
    HexLocation walk = locate_in_hex_newton_only(c, point.xyz);
    HexLocation walk_boxed = locate_in_hex_walk(c, point.xyz);
    float values[8] = float[8](0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f);
    result = vec4(loc.inside ? 1.0f : 0.0f, float(loc.iterations + loc.outcome + int(hex_exit_face(walk.uvw)) + int(hex_exit_face(walk_boxed.uvw))), cyl_atan2(point.y, point.x),
                  interpolate_trilinear(values, loc.uvw) + cyl_radius(point.x, point.y));
}
