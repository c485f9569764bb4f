// Ray set-up, sample placement, transfer function, opacity correction and compositing: the
// float instantiation of runtime/render/camera.h (generate_ray), runtime/render/ray_sampling.h and
// runtime/render/transfer_function.h (tf_table_lookup), term by term and in the same order. Every
// intermediate is `precise`, so no multiply-add is fused where the C++ rounds twice: sample
// positions then equal the CPU float renderer's wherever the driver's division and square root
// are correctly rounded (lavapipe's are), and the two test the same cells.
// std::min(a, b) is `b < a ? b : a` and std::max(a, b) is `a < b ? b : a`; GLSL's min and max
// may treat NaN and signed zeros otherwise, so the helpers below spell them out.
#ifndef CYLACC_SHADERS_RAYCAST_SAMPLING_GLSL
#define CYLACC_SHADERS_RAYCAST_SAMPLING_GLSL

float std_min(float a, float b) { return b < a ? b : a; }
float std_max(float a, float b) { return a < b ? b : a; }

struct RaySetup {
    vec3 origin;
    vec3 direction;
};

// generate_ray: the ray through the centre of pixel (px, py), py = 0 the top row.
RaySetup generate_ray(uint px, uint py) {
    precise float sx = 2.0f * ((float(px) + 0.5f) * P.up_invw.w) - 1.0f;
    precise float sy = 1.0f - 2.0f * ((float(py) + 0.5f) * P.box_lo.w);
    precise vec3 d;
    d.x = (P.forward_sor.x + sx * P.right_term.x) + sy * P.up_invw.x;
    d.y = (P.forward_sor.y + sx * P.right_term.y) + sy * P.up_invw.y;
    d.z = (P.forward_sor.z + sx * P.right_term.z) + sy * P.up_invw.z;
    precise float len2 = (d.x * d.x + d.y * d.y) + d.z * d.z;
    precise float inv_len = 1.0f / sqrt(len2);
    precise vec3 dir = vec3(inv_len * d.x, inv_len * d.y, inv_len * d.z);
    return RaySetup(P.eye_step.xyz, dir);
}

// intersect_ray_aabb: slab test, axes with a zero direction tested by position; entry ≥ 0.
bool intersect_ray_box(vec3 o, vec3 d, vec3 lo, vec3 hi, out float t0, out float t1) {
    float t_near = 0.0f;
    float t_far = uintBitsToFloat(0x7f800000u);  // +inf
    t0 = 0.0f;
    t1 = 0.0f;
    for (int axis = 0; axis < 3; ++axis) {
        if (d[axis] == 0.0f) {
            if (o[axis] < lo[axis] || o[axis] > hi[axis]) return false;
            continue;
        }
        precise float ta = (lo[axis] - o[axis]) / d[axis];
        precise float tb = (hi[axis] - o[axis]) / d[axis];
        t_near = std_max(t_near, std_min(ta, tb));
        t_far = std_min(t_far, std_max(ta, tb));
    }
    if (!(t_near <= t_far)) return false;
    t0 = t_near;
    t1 = t_far;
    return true;
}

float sample_t(uint k, float step) {
    precise float t = (float(k) + 0.5f) * step;
    return t;
}

uint first_sample_index(float t0, float step) {
    precise float q = t0 / step - 0.5f;
    float k = ceil(q);
    if (!(k < float(kMaxSampleIndex))) return kMaxSampleIndex;
    uint first = k > 0.0f ? uint(k) : 0u;
    if (sample_t(first, step) < t0) ++first;
    return first;
}

// Sample point o + t·d, rounded as Vec3's operator+ and operator*(T, Vec3) round.
vec3 sample_point(RaySetup ray, float t) {
    precise vec3 p = vec3(ray.origin.x + t * ray.direction.x, ray.origin.y + t * ray.direction.y,
                          ray.origin.z + t * ray.direction.z);
    return p;
}

layout(buffer_reference, std430, buffer_reference_align = 16) readonly buffer TfTableRef {
    TfTableEntries entries;
};

// tf_table_lookup: linear interpolation between table entries; NaN maps to entry 0.
vec4 tf_lookup(TfTableRef table, float value) {
    const float last = float(kTfTableSize - 1u);
    precise float x = (value - P.tf.x) * P.tf.y;
    precise float xs = x > 0.0f ? std_min(x, 1.0f) * last : 0.0f;
    uint i = min(uint(floor(xs)), kTfTableSize - 2u);
    precise float f = xs - float(i);
    vec4 e0 = table.entries.rgba[i];
    vec4 e1 = table.entries.rgba[i + 1u];
    precise vec4 c = vec4(e0.x + f * (e1.x - e0.x), e0.y + f * (e1.y - e0.y), e0.z + f * (e1.z - e0.z),
                          e0.w + f * (e1.w - e0.w));
    return c;
}

// correct_opacity: α' = 1 − (1 − α)^(step / reference step). GLSL's pow is not std::pow, so α'
// agrees with the CPU within the Vulkan bound on pow, not bit for bit.
float correct_opacity(float alpha, float step_over_reference) {
    float a = std_min(std_max(alpha, 0.0f), 1.0f);
    if (a >= 1.0f) return 1.0f;  // pow(0, y) is the one case GLSL leaves to the driver's log2
    precise float r = 1.0f - pow(1.0f - a, step_over_reference);
    return r;
}

// composite_front_to_back, premultiplied accumulation.
void composite(inout vec4 acc, vec4 c, float alpha) {
    precise float w = (1.0f - acc.w) * alpha;
    precise vec4 next = vec4(acc.x + w * c.x, acc.y + w * c.y, acc.z + w * c.z, acc.w + w);
    acc = next;
}

// shade_headlight: the headlight Phong term on the gradient; a zero gradient leaves c as it is.
// GLSL's pow and sqrt are within the Vulkan bounds of the CPU's, not bit for bit; the rest is
// `precise`, or the optimiser fuses the lighting into multiply-adds.
vec4 shade_headlight(vec4 c, vec3 gradient, vec3 direction) {
    precise float len2 = (gradient.x * gradient.x + gradient.y * gradient.y) + gradient.z * gradient.z;
    if (!(len2 > 0.0f)) return c;
    precise float along = (gradient.x * direction.x + gradient.y * direction.y) + gradient.z * direction.z;
    precise float cosine = std_min(abs(along) / sqrt(len2), 1.0f);
    precise float lit = kShadingAmbient + kShadingDiffuse * cosine;
    precise float highlight = kShadingSpecular * pow(cosine, kShadingShininess);
    precise vec3 shaded = vec3(c.x * lit + highlight, c.y * lit + highlight, c.z * lit + highlight);
    return vec4(std_min(shaded.x, 1.0f), std_min(shaded.y, 1.0f), std_min(shaded.z, 1.0f), c.w);
}

#endif  // CYLACC_SHADERS_RAYCAST_SAMPLING_GLSL
