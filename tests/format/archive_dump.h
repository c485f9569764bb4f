#pragma once
// The parts of archive_dump (tests/format/archive_dump.cpp): what the C++ reader sees in an
// archive, written as JSON for the Python tests that read the same files from
// schemas/cylacc.ksy and schemas/ARCHIVE.md alone.
#include <cstddef>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "format/archive/archive_reader.h"

namespace cylacc::test {

// Every record of every section, as the C++ reader's typed views give them: a section's entry
// in "sections" is its records (fields in the order of the spec's record tables, vectors as
// arrays), its JSON text as a string, or null for a kind the reader does not know.
nlohmann::json archive_records(const std::filesystem::path& path);

// Locates every point of `points` (f32 x, y, z triples in the axis frame) through every
// structure the archive stores, as format/geometry/locate.h does, and writes per structure and point
// the cell found and the work counted, with the grid leaf and the point's structure
// coordinates: what a reader written from the spec must reproduce.
nlohmann::json locate_points(const std::filesystem::path& archive, const std::filesystem::path& points);

}  // namespace cylacc::test
