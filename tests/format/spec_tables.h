#pragma once
// Reading schemas/ARCHIVE.md's tables in tests, so that every layout, kind registry and finding
// code in C++ is checked against the one written specification. A table is the markdown table
// that follows a `<!-- layout: NAME -->` marker.
#include <catch2/catch.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <map>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "format/archive/archive_report.h"
#include "format/archive/archive_validate.h"
#include "format/geometry/vec3.h"

namespace cylacc::test {

using SpecRow = std::vector<std::string>;

inline std::string trim_spec_cell(const std::string& s) {
    const auto a = s.find_first_not_of(" \t`");
    const auto b = s.find_last_not_of(" \t`");
    return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

// The rows of the table NAME, header and separator skipped; requires the table to exist.
inline std::vector<SpecRow> spec_table(const std::string& name) {
    std::ifstream in(std::string(CYLACC_SOURCE_DIR) + "/schemas/ARCHIVE.md");
    REQUIRE(in);
    std::string line;
    while (std::getline(in, line) && line != "<!-- layout: " + name + " -->") {}
    std::vector<SpecRow> rows;
    int seen = 0;
    while (std::getline(in, line) && !line.empty() && line[0] == '|') {
        if (seen++ < 2) continue;
        SpecRow row;
        std::stringstream cells(line.substr(1));
        std::string cell;
        while (std::getline(cells, cell, '|')) row.push_back(trim_spec_cell(cell));
        rows.push_back(row);
    }
    INFO("table " << name);
    REQUIRE(!rows.empty());
    return rows;
}

// The spec's name of a field's type: u8 … u64, f32, f64, and T[n] for arrays and vectors.
template <class T>
struct SpecType;
template <> struct SpecType<std::uint8_t> { static std::string name() { return "u8"; } };
template <> struct SpecType<std::uint16_t> { static std::string name() { return "u16"; } };
template <> struct SpecType<std::uint32_t> { static std::string name() { return "u32"; } };
template <> struct SpecType<std::uint64_t> { static std::string name() { return "u64"; } };
template <> struct SpecType<float> { static std::string name() { return "f32"; } };
template <> struct SpecType<double> { static std::string name() { return "f64"; } };
template <class T>
struct SpecType<Vec3<T>> {
    static std::string name() { return SpecType<T>::name() + "[3]"; }
};
template <class T, std::size_t N>
struct SpecType<std::array<T, N>> {
    static std::string name() { return SpecType<T>::name() + "[" + std::to_string(N) + "]"; }
};
template <class T, std::size_t N>
struct SpecType<T[N]> {
    static std::string name() { return SpecType<T>::name() + "[" + std::to_string(N) + "]"; }
};

struct SpecField {
    std::size_t offset, size;
    std::string type = {};  // the spec's type name; empty: not compared
};

// A struct layout table (offset | size | field | type | ...) against the C++ offsets, sizes and,
// where given, types: same fields, same places, no gaps, and the struct's total size.
inline void check_layout(const std::string& table, const std::map<std::string, SpecField>& cxx, std::size_t total) {
    const auto rows = spec_table(table);
    std::size_t end = 0;
    for (const SpecRow& row : rows) {
        INFO(table << " row " << row.at(2));
        REQUIRE(cxx.count(row.at(2)) == 1);
        CHECK(std::stoul(row.at(0)) == cxx.at(row.at(2)).offset);
        CHECK(std::stoul(row.at(1)) == cxx.at(row.at(2)).size);
        if (!cxx.at(row.at(2)).type.empty()) CHECK(row.at(3) == cxx.at(row.at(2)).type);
        CHECK(std::stoul(row.at(0)) == end);  // the spec itself has no gaps
        end = std::stoul(row.at(0)) + std::stoul(row.at(1));
    }
    CHECK(rows.size() == cxx.size());
    CHECK(end == total);
}

// A finding-code table (code | severity | pass | summary) against the C++ registry, row by row.
inline void check_codes(const std::string& table, std::span<const FindingCode> codes) {
    const auto rows = spec_table(table);
    REQUIRE(rows.size() == codes.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
        INFO(table << " code " << rows[i].at(0));
        CHECK(rows[i].at(0) == codes[i].code);
        CHECK(rows[i].at(1) == severity_name(codes[i].severity));
        CHECK(rows[i].at(2) == codes[i].pass);
        CHECK(rows[i].at(3) == codes[i].summary);
    }
}

}  // namespace cylacc::test

#define CYLACC_SPEC_FIELD(T, m) {#m, ::cylacc::test::SpecField{offsetof(T, m), sizeof(T::m)}}
// The same with the member's type, compared with the table's Type column.
#define CYLACC_SPEC_TYPED_FIELD(T, m) \
    {#m, ::cylacc::test::SpecField{offsetof(T, m), sizeof(T::m), ::cylacc::test::SpecType<decltype(T::m)>::name()}}
