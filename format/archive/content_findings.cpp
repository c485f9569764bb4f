#include "format/archive/content_findings.h"

#include <array>

namespace cylacc {

std::span<const FindingCode> content_finding_codes() {
    using pass::kContent;
    // Keep equal to the table "Content codes" in schemas/ARCHIVE.md (tests/bake compares them).
    // The reader (SceneArchive) reports the ones marked R; cylacc-validate adds the others.
    static constexpr std::array kCodes = {
        FindingCode{"K001", Severity::kError, kContent, "metadata missing or malformed"},            // R
        FindingCode{"K002", Severity::kError, kContent, "metadata counts differ from the mesh sections"},  // R
        FindingCode{"K003", Severity::kError, kContent, "mesh section missing"},                     // R
        FindingCode{"K010", Severity::kError, kContent, "connectivity index out of range"},          // R
        FindingCode{"K011", Severity::kError, kContent, "position not finite"},                      // R
        FindingCode{"K012", Severity::kError, kContent, "vertex used by no cell"},                   // R
        FindingCode{"K020", Severity::kError, kContent, "per-cell bounds of the wrong count, order or flags"},  // R
        FindingCode{"K021", Severity::kError, kContent, "stored bounds do not contain the cell"},    // R
        FindingCode{"K022", Severity::kError, kContent, "stored bounds differ from bounds recomputed from the mesh"},
        FindingCode{"K030", Severity::kError, kContent, "field names missing or malformed"},         // R
        FindingCode{"K031", Severity::kError, kContent, "field values not listed in the field names"},  // R
        FindingCode{"K032", Severity::kError, kContent, "field values count differs from the vertex count"},  // R
        FindingCode{"K033", Severity::kError, kContent, "listed field frame without its section"},   // R
        FindingCode{"K034", Severity::kError, kContent, "field tuple names malformed"},              // R
        FindingCode{"K035", Severity::kError, kContent, "field tuples not listed in the field tuple names"},  // R
        FindingCode{"K036", Severity::kError, kContent, "field tuples count differs from the vertex or cell count times the components"},  // R
        FindingCode{"K037", Severity::kError, kContent, "listed field tuple frame without its section"},  // R
        FindingCode{"K038", Severity::kError, kContent, "field tuple value not finite"},             // R
        FindingCode{"K040", Severity::kError, kContent, "structure incomplete"},                     // R
        FindingCode{"K041", Severity::kError, kContent, "structure header counts differ from its sections"},  // R
        FindingCode{"K042", Severity::kError, kContent, "structure space differs from its kind"},    // R
        FindingCode{"K043", Severity::kError, kContent, "grid resolution differs from the top cell count"},  // R
        FindingCode{"K044", Severity::kError, kContent, "grid top cell's leaves outside the leaf array"},  // R
        FindingCode{"K045", Severity::kError, kContent, "grid leaf range outside the references"},   // R
        FindingCode{"K046", Severity::kError, kContent, "structure reference not below the cell count"},  // R
        FindingCode{"K047", Severity::kError, kContent, "BVH child index out of range or not after its parent"},  // R
        FindingCode{"K048", Severity::kError, kContent, "BVH leaf references outside the reference array"},  // R
        FindingCode{"K049", Severity::kError, kContent, "BVH deeper than its header or the traversal limit"},  // R (header)
        FindingCode{"K050", Severity::kError, kContent, "cell unreachable through a structure"},
        FindingCode{"K051", Severity::kError, kContent, "BVH box does not contain its children or its cells"},
        FindingCode{"K052", Severity::kError, kContent, "BVH node not reached exactly once from the root"},
        FindingCode{"K053", Severity::kError, kContent, "grid leaf references not ascending"},
        FindingCode{"K060", Severity::kError, kContent, "bake metadata malformed"},                  // R
        FindingCode{"K061", Severity::kError, kContent, "boundary surface malformed"},               // R
        FindingCode{"K062", Severity::kError, kContent, "cell neighbours malformed"},                // R
        FindingCode{"K063", Severity::kError, kContent, "cell neighbours differ from the mesh's shared faces"},
        FindingCode{"K064", Severity::kError, kContent, "periodic turns malformed"},                 // R
        FindingCode{"K065", Severity::kError, kContent, "position residuals malformed"},             // R
        FindingCode{"K066", Severity::kError, kContent, "double cells malformed"},                   // R
    };
    return kCodes;
}

}  // namespace cylacc
