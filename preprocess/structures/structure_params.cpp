#include "preprocess/structures/structure_params.h"

#include <cmath>

#include "format/common/error.h"

namespace cylacc {
namespace {

// A limit as the messages print it: 64, not 64.000000.
std::string whole(double limit) { return std::to_string(static_cast<long long>(limit)); }

}  // namespace

void check_structure_params(const StructureParams& p, const std::string& subject) {
    if (!std::isfinite(p.lambda1) || p.lambda1 <= 0 || p.lambda1 > StructureParams::kMaxLambda1)
        throw InputError(subject, "lambda1 must be in (0, " + whole(StructureParams::kMaxLambda1) + "], got " +
                                      std::to_string(p.lambda1));
    if (!std::isfinite(p.lambda2) || p.lambda2 <= 0 || p.lambda2 > StructureParams::kMaxLambda2)
        throw InputError(subject, "lambda2 must be in (0, " + whole(StructureParams::kMaxLambda2) + "], got " +
                                      std::to_string(p.lambda2));
    if (p.bvh_leaf_size < 1 || p.bvh_leaf_size > StructureParams::kMaxBvhLeafSize)
        throw InputError(subject, "leaf size must be in [1, " + whole(StructureParams::kMaxBvhLeafSize) + "], got " +
                                      std::to_string(p.bvh_leaf_size));
}

}  // namespace cylacc
