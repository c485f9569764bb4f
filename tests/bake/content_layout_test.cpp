// Pins format/archive/content_layout.h, format/archive/boundary_layout.h and the content codes of
// format/archive/scene_archive.cpp to the tables of schemas/ARCHIVE.md, read and parsed here.
#include <catch2/catch.hpp>

#include <cstddef>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "format/archive/boundary_layout.h"
#include "format/archive/content_layout.h"
#include "format/archive/scene_archive.h"
#include "tests/format/spec_tables.h"

using namespace cylacc;

using test::check_codes;
using test::check_layout;

TEST_CASE("cylindrical box record matches the spec table") {
    using R = CellCylBoxRecord;
    const std::size_t box = offsetof(R, box);
    check_layout("CellCylBox",
                 {{"r_min", {box + offsetof(CylBoxF, r_min), 4}},
                  {"r_max", {box + offsetof(CylBoxF, r_max), 4}},
                  {"theta_min", {box + offsetof(CylBoxF, theta_min), 4}},
                  {"theta_max", {box + offsetof(CylBoxF, theta_max), 4}},
                  {"h_min", {box + offsetof(CylBoxF, h_min), 4}},
                  {"h_max", {box + offsetof(CylBoxF, h_max), 4}},
                  {"cell", {offsetof(R, cell), sizeof(R::cell)}},
                  {"flags", {offsetof(R, flags), sizeof(R::flags)}}},
                 sizeof(R));
}

TEST_CASE("boundary surface header matches the spec table") {
    using H = BoundarySurfaceHeader;
    check_layout("BoundarySurfaceHeader",
                 {{"vertex_count", {offsetof(H, vertex_count), 4}},
                  {"triangle_count", {offsetof(H, triangle_count), 4}},
                  {"quad_count", {offsetof(H, quad_count), 4}},
                  {"reserved", {offsetof(H, reserved), 4}}},
                 sizeof(H));
}

TEST_CASE("content codes match the spec table") {
    check_codes("ContentCodes", content_finding_codes());
}
