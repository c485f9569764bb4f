#include "runtime/probe/point_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "format/common/atomic_file.h"
#include "format/common/error.h"

namespace cylacc {
namespace {

enum class TableFormat { kCsv, kNpy };

TableFormat table_format(const std::filesystem::path& path, const char* what) {
    const std::string ext = path.extension().string();
    if (ext == ".csv") return TableFormat::kCsv;
    if (ext == ".npy") return TableFormat::kNpy;
    throw InputError(path.string(), std::string("expected a .csv or .npy ") + what + " file, got '" + ext + "'");
}

std::string read_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path.string(), "cannot open the points file");
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void check_finite(const std::filesystem::path& path, const Vec3d& p, const std::string& where) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw InputError(path.string(), where + ": a coordinate is not a finite number");
}

// A CSV field as a number; false unless the whole field (spaces aside) is one.
bool parse_number(std::string field, double& out) {
    const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
    while (!field.empty() && space(field.back())) field.pop_back();
    std::size_t start = 0;
    while (start < field.size() && space(field[start])) ++start;
    field = field.substr(start);
    if (field.empty()) return false;
    char* end = nullptr;
    out = std::strtod(field.c_str(), &end);
    return end == field.c_str() + field.size();
}

std::vector<Vec3d> read_csv_points(const std::filesystem::path& path) {
    std::istringstream in(read_file(path));
    std::vector<Vec3d> points;
    std::string line;
    bool first = true;
    for (std::size_t number = 1; std::getline(in, line); ++number) {
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        std::vector<std::string> fields;
        std::stringstream row(line);
        for (std::string f; std::getline(row, f, ',');) fields.push_back(f);
        if (!line.empty() && line.back() == ',') fields.emplace_back();
        double v[3] = {0, 0, 0};
        const bool numeric = fields.size() == 3 && parse_number(fields[0], v[0]) && parse_number(fields[1], v[1]) &&
                             parse_number(fields[2], v[2]);
        const bool header = first && !numeric;
        first = false;
        if (header) continue;
        if (!numeric)
            throw InputError(path.string(), "line " + std::to_string(number) + ": expected three numbers x,y,z, got '" +
                                                line.substr(0, 80) + "'");
        points.push_back({v[0], v[1], v[2]});
        check_finite(path, points.back(), "line " + std::to_string(number));
    }
    return points;
}

// The value of `key` in a .npy header's dictionary text, up to the next top-level comma or brace.
std::string npy_header_value(const std::string& header, const std::string& key, const std::filesystem::path& path) {
    const std::size_t at = header.find("'" + key + "'");
    if (at == std::string::npos) throw InputError(path.string(), "the .npy header has no '" + key + "'");
    std::size_t begin = header.find(':', at);
    if (begin == std::string::npos) throw InputError(path.string(), "malformed .npy header");
    ++begin;
    int depth = 0;
    std::size_t end = begin;
    for (; end < header.size(); ++end) {
        const char c = header[end];
        if (c == '(' || c == '[') ++depth;
        if (c == ')' || c == ']') --depth;
        if (depth == 0 && (c == ',' || c == '}')) break;
    }
    std::string value = header.substr(begin, end - begin);
    value.erase(0, value.find_first_not_of(' '));
    return value;
}

std::vector<Vec3d> read_npy_points(const std::filesystem::path& path) {
    const std::string bytes = read_file(path);
    if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0)
        throw InputError(path.string(), "not a .npy file (no \\x93NUMPY magic)");
    const auto byte = [&](std::size_t i) { return std::size_t(static_cast<unsigned char>(bytes[i])); };
    const std::size_t major = byte(6);
    const std::size_t length_bytes = major == 1 ? 2 : 4;
    if (major < 1 || major > 3 || bytes.size() < 8 + length_bytes)
        throw InputError(path.string(), "unsupported .npy version " + std::to_string(major));
    std::size_t header_length = 0;
    for (std::size_t k = 0; k < length_bytes; ++k) header_length |= byte(8 + k) << (8 * k);
    const std::size_t data_offset = 8 + length_bytes + header_length;
    if (data_offset > bytes.size()) throw InputError(path.string(), "the .npy header runs past the end of the file");
    const std::string header = bytes.substr(8 + length_bytes, header_length);

    const std::string descr = npy_header_value(header, "descr", path);
    const std::size_t item = descr == "'<f8'" ? 8 : descr == "'<f4'" ? 4 : 0;
    if (!item) throw InputError(path.string(), "expected little-endian float64 or float32 points, got dtype " + descr);
    const bool fortran = npy_header_value(header, "fortran_order", path) == "True";
    const std::string shape = npy_header_value(header, "shape", path);
    unsigned long long rows = 0;
    int used = 0;
    if (std::sscanf(shape.c_str(), "(%llu, 3)%n", &rows, &used) != 1 || std::size_t(used) != shape.size())
        throw InputError(path.string(), "expected points of shape (N, 3), got shape " + shape);
    if (rows > (bytes.size() - data_offset) / (3 * item))
        throw InputError(path.string(), "the .npy data is shorter than its shape " + shape + " says");

    std::vector<Vec3d> points(rows);
    const auto element = [&](std::size_t i, std::size_t j) {
        const std::size_t index = fortran ? j * rows + i : i * 3 + j;
        const char* at = bytes.data() + data_offset + index * item;
        if (item == 8) {
            double d;
            std::memcpy(&d, at, 8);
            return d;
        }
        float f;
        std::memcpy(&f, at, 4);
        return double(f);
    };
    for (std::size_t i = 0; i < rows; ++i) {
        points[i] = {element(i, 0), element(i, 1), element(i, 2)};
        check_finite(path, points[i], "point " + std::to_string(i));
    }
    return points;
}

std::string number_text(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

void write_csv(const ProbeTable& t, AtomicFile& file) {
    std::string out = "x,y,z,cell,found";
    for (const std::string& c : t.value_columns) out += "," + c;
    out += "\n";
    const std::size_t k = t.value_columns.size();
    for (std::size_t i = 0; i < t.points.size(); ++i) {
        const bool found = t.cells[i] != kNoCell;
        out += number_text(t.points[i].x) + "," + number_text(t.points[i].y) + "," + number_text(t.points[i].z) + "," +
               (found ? std::to_string(t.cells[i]) : "-1") + "," + (found ? "1" : "0");
        for (std::size_t j = 0; j < k; ++j) out += "," + number_text(t.values[i * k + j]);
        out += "\n";
        if (out.size() > (1u << 20)) {
            file.write(out.data(), out.size());
            out.clear();
        }
    }
    file.write(out.data(), out.size());
}

std::string npy_name(const std::string& name) {
    std::string quoted = "'";
    for (char c : name) {
        if (c == '\'' || c == '\\') quoted += '\\';
        quoted += c;
    }
    return quoted + "'";
}

void write_npy(const ProbeTable& t, AtomicFile& file) {
    std::string descr = "[('x', '<f8'), ('y', '<f8'), ('z', '<f8'), ('cell', '<i8'), ('found', '|b1')";
    for (const std::string& c : t.value_columns) descr += ", (" + npy_name(c) + ", '<f8')";
    descr += "]";
    std::string header = "{'descr': " + descr + ", 'fortran_order': False, 'shape': (" +
                         std::to_string(t.points.size()) + ",), }";
    // Version 2 (4-byte header length): the names may be long. Data starts 64-byte aligned.
    const std::size_t preamble = 12;
    header.append((64 - (preamble + header.size() + 1) % 64) % 64, ' ');
    header += '\n';
    std::string head = std::string("\x93NUMPY\x02\x00", 8);
    for (int b = 0; b < 4; ++b) head += char((header.size() >> (8 * b)) & 0xff);
    file.write(head.data(), head.size());
    file.write(header.data(), header.size());

    const std::size_t k = t.value_columns.size();
    const std::size_t row_size = 3 * 8 + 8 + 1 + 8 * k;
    const std::size_t rows_per_write = std::max<std::size_t>(1, (1u << 20) / row_size);
    std::vector<char> rows(rows_per_write * row_size);
    for (std::size_t i = 0; i < t.points.size(); ++i) {
        char* at = rows.data() + (i % rows_per_write) * row_size;
        for (double v : {t.points[i].x, t.points[i].y, t.points[i].z}) std::memcpy(at, &v, 8), at += 8;
        const bool found = t.cells[i] != kNoCell;
        const std::int64_t cell = found ? std::int64_t{t.cells[i]} : -1;
        std::memcpy(at, &cell, 8), at += 8;
        *at++ = found ? 1 : 0;
        for (std::size_t j = 0; j < k; ++j) std::memcpy(at, &t.values[i * k + j], 8), at += 8;
        if ((i + 1) % rows_per_write == 0 || i + 1 == t.points.size())
            file.write(rows.data(), ((i % rows_per_write) + 1) * row_size);
    }
}

}  // namespace

std::vector<Vec3d> read_points(const std::filesystem::path& path) {
    return table_format(path, "points") == TableFormat::kCsv ? read_csv_points(path) : read_npy_points(path);
}

std::vector<std::string> probe_column_names(std::span<const ProbeField> fields) {
    bool several_frames = false;
    for (const ProbeField& f : fields)
        for (const ProbeField& g : fields) several_frames = several_frames || (f.name == g.name && f.frame != g.frame);
    std::vector<std::string> names;
    for (const ProbeField& f : fields) names.push_back(several_frames ? f.name + "@" + std::to_string(f.frame) : f.name);
    return names;
}

void write_probe_table(const ProbeTable& table, const std::filesystem::path& path) {
    const TableFormat format = table_format(path, "output");
    AtomicFile file(path);
    if (format == TableFormat::kCsv) write_csv(table, file);
    else write_npy(table, file);
    file.commit();
}

}  // namespace cylacc
