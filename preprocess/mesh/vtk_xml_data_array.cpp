#include "preprocess/mesh/vtk_xml_data_array.h"

#include <zlib.h>

#include <charconv>
#include <cstring>
#include <limits>
#include <optional>

#include "format/common/error.h"
#include "preprocess/mesh/base64.h"

namespace cylacc {
namespace {

// deflate's worst-case expansion limit (zlib technical details: 1032:1), plus slack for the
// stream header of tiny blocks.
constexpr std::uint64_t kMaxZlibRatio = 1032;
constexpr std::uint64_t kZlibSlack = 64;

std::string quoted(const VtkXmlArray& a) { return "DataArray '" + a.name + "'"; }

// The bytes of one array in file order, from a raw view or from base64 text.
class ByteSource {
public:
    explicit ByteSource(std::string_view raw) : raw_(raw) {}
    explicit ByteSource(Base64Reader reader) : b64_(std::move(reader)) {}

    std::uint64_t max_remaining() const { return b64_ ? b64_->max_remaining() : raw_.size() - pos_; }

    // Returns false when fewer than `size` bytes remain (or base64 is malformed: see problem()).
    bool read(void* out, std::size_t size) {
        if (b64_) return b64_->read(out, size) == size;
        if (size > raw_.size() - pos_) return false;
        std::memcpy(out, raw_.data() + pos_, size);
        pos_ += size;
        return true;
    }
    // Raw sources hand out their bytes without a copy.
    std::optional<std::string_view> view(std::size_t size) {
        if (b64_ || size > raw_.size() - pos_) return std::nullopt;
        std::string_view v = raw_.substr(pos_, size);
        pos_ += size;
        return v;
    }
    std::string problem() const {
        if (b64_ && !b64_->error().empty()) return b64_->error();
        return "the data ends early";
    }

private:
    std::string_view raw_;
    std::size_t pos_ = 0;
    std::optional<Base64Reader> b64_;
};

std::uint64_t read_header_word(ByteSource& src, const VtkXmlEncoding& enc, const VtkXmlArray& a,
                               const std::string& subject, const char* what) {
    std::uint64_t v = 0;
    if (enc.header64) {
        if (!src.read(&v, 8)) throw InputError(subject, quoted(a) + ": cannot read the " + what + ": " + src.problem());
        if (enc.big_endian) v = __builtin_bswap64(v);
    } else {
        std::uint32_t w = 0;
        if (!src.read(&w, 4)) throw InputError(subject, quoted(a) + ": cannot read the " + what + ": " + src.problem());
        if (enc.big_endian) w = __builtin_bswap32(w);
        v = w;
    }
    return v;
}

// Produces the `bytes` bytes of the array's data from a binary source (header + payload).
// `storage` receives them unless the source can lend a view.
std::string_view binary_payload(ByteSource& src, const VtkXmlEncoding& enc, const VtkXmlArray& a,
                                std::uint64_t bytes, const std::string& subject, std::vector<char>& storage) {
    const std::size_t word = enc.header64 ? 8 : 4;
    if (!enc.zlib) {
        const std::uint64_t declared = read_header_word(src, enc, a, subject, "size header");
        if (declared != bytes)
            throw InputError(subject, quoted(a) + ": its header declares " + std::to_string(declared) +
                                          " bytes but " + std::to_string(bytes) + " are expected");
        if (bytes > src.max_remaining())
            throw InputError(subject, quoted(a) + ": declares " + std::to_string(bytes) +
                                          " bytes but the file holds at most " +
                                          std::to_string(src.max_remaining()));
        if (auto v = src.view(static_cast<std::size_t>(bytes))) return *v;
        storage.resize(static_cast<std::size_t>(bytes));
        if (!src.read(storage.data(), storage.size()))
            throw InputError(subject, quoted(a) + ": cannot read its " + std::to_string(bytes) + " bytes: " +
                                          src.problem());
        return {storage.data(), storage.size()};
    }

    const std::uint64_t blocks = read_header_word(src, enc, a, subject, "compression header");
    const std::uint64_t block_size = read_header_word(src, enc, a, subject, "compression header");
    const std::uint64_t last_size = read_header_word(src, enc, a, subject, "compression header");
    if (blocks > src.max_remaining() / word)
        throw InputError(subject, quoted(a) + ": declares " + std::to_string(blocks) +
                                      " compressed blocks, more than the file can hold");
    if (last_size > block_size)
        throw InputError(subject, quoted(a) + ": its last compressed block (" + std::to_string(last_size) +
                                      " bytes) is larger than the block size (" + std::to_string(block_size) + ")");
    std::uint64_t total = 0;
    if (blocks > 0) {
        const std::uint64_t tail = last_size == 0 ? block_size : last_size;
        if (block_size != 0 && blocks - 1 > (std::numeric_limits<std::uint64_t>::max() - tail) / block_size)
            throw InputError(subject, quoted(a) + ": its compressed block sizes overflow");
        total = (blocks - 1) * block_size + tail;
    }
    if (total != bytes)
        throw InputError(subject, quoted(a) + ": its compression header declares " + std::to_string(total) +
                                      " bytes but " + std::to_string(bytes) + " are expected");
    std::vector<std::uint64_t> compressed(static_cast<std::size_t>(blocks));
    std::uint64_t compressed_total = 0;
    for (std::uint64_t& c : compressed) {
        c = read_header_word(src, enc, a, subject, "compressed block sizes");
        if (c > src.max_remaining())
            throw InputError(subject, quoted(a) + ": a compressed block of " + std::to_string(c) +
                                          " bytes is larger than the rest of the file");
        compressed_total += c;
    }
    if (compressed_total > src.max_remaining())
        throw InputError(subject, quoted(a) + ": its compressed blocks (" + std::to_string(compressed_total) +
                                      " bytes) are larger than the rest of the file");
    if (bytes > compressed_total * kMaxZlibRatio + blocks * kZlibSlack)
        throw InputError(subject, quoted(a) + ": declares " + std::to_string(bytes) + " bytes from " +
                                      std::to_string(compressed_total) + " compressed bytes, more than zlib can expand");

    std::vector<char> packed;
    std::string_view in;
    if (auto v = src.view(static_cast<std::size_t>(compressed_total))) {
        in = *v;
    } else {
        packed.resize(static_cast<std::size_t>(compressed_total));
        if (!src.read(packed.data(), packed.size()))
            throw InputError(subject, quoted(a) + ": cannot read its compressed blocks: " + src.problem());
        in = {packed.data(), packed.size()};
    }
    storage.resize(static_cast<std::size_t>(bytes));
    std::size_t in_pos = 0;
    std::size_t out_pos = 0;
    for (std::size_t b = 0; b < compressed.size(); ++b) {
        const std::uint64_t expect = (b + 1 == compressed.size() && last_size != 0) ? last_size : block_size;
        uLongf out_len = static_cast<uLongf>(expect);
        const int rc = ::uncompress(reinterpret_cast<Bytef*>(storage.data() + out_pos), &out_len,
                                    reinterpret_cast<const Bytef*>(in.data() + in_pos),
                                    static_cast<uLong>(compressed[b]));
        if (rc != Z_OK || out_len != expect)
            throw InputError(subject, quoted(a) + ": compressed block " + std::to_string(b) + " of " +
                                          std::to_string(compressed.size()) + " does not decompress to " +
                                          std::to_string(expect) + " bytes (" +
                                          (rc == Z_OK ? "it gives " + std::to_string(out_len) : std::string(zError(rc))) +
                                          ")");
        in_pos += static_cast<std::size_t>(compressed[b]);
        out_pos += static_cast<std::size_t>(expect);
    }
    return {storage.data(), storage.size()};
}

}  // namespace

VtkXmlArray parse_data_array(const pugi::xml_node& node, const std::string& subject) {
    VtkXmlArray a;
    a.name = node.attribute("Name").as_string();
    const std::string type = node.attribute("type").as_string();
    const auto t = parse_xml_scalar_type(type);
    if (!t) throw InputError(subject, quoted(a) + " has unsupported type '" + type + "'");
    a.type = *t;
    if (const pugi::xml_attribute comp = node.attribute("NumberOfComponents")) {
        const std::string s = comp.as_string();
        long long c = 0;
        const auto r = std::from_chars(s.data(), s.data() + s.size(), c);
        if (r.ec != std::errc() || r.ptr != s.data() + s.size() || c < 1 || c > 1 << 16)
            throw InputError(subject, quoted(a) + " has a bad NumberOfComponents '" + s + "'");
        a.components = static_cast<std::size_t>(c);
    }
    const std::string format = node.attribute("format").as_string();
    if (format == "ascii") {
        a.format = VtkXmlArray::Format::Ascii;
    } else if (format == "binary") {
        a.format = VtkXmlArray::Format::Binary;
    } else if (format == "appended") {
        a.format = VtkXmlArray::Format::Appended;
        const std::string s = node.attribute("offset").as_string();
        const auto r = std::from_chars(s.data(), s.data() + s.size(), a.offset);
        if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size())
            throw InputError(subject, quoted(a) + " has a bad appended-data offset '" + s + "'");
    } else {
        throw InputError(subject, quoted(a) + " has unsupported format '" + format + "'");
    }
    a.text = node.child_value();
    return a;
}

template <class T>
std::vector<T> decode_array(const VtkXmlArray& a, const VtkXmlEncoding& enc, std::size_t count,
                            const std::string& subject) {
    std::vector<T> out;
    if (a.format == VtkXmlArray::Format::Ascii) {
        // Every value takes at least one character and a separator.
        if (count > a.text.size() / 2 + 1)
            throw InputError(subject, quoted(a) + ": " + std::to_string(count) +
                                          " values are expected but its text is only " +
                                          std::to_string(a.text.size()) + " characters");
        out.resize(count);
        std::size_t pos = 0;
        std::string problem = parse_ascii(a.type, a.text, pos, count, out.data());
        if (problem.empty() && a.text.find_first_not_of(" \t\r\n", pos) != std::string_view::npos)
            problem = "has more than the " + std::to_string(count) + " values expected";
        if (!problem.empty()) throw InputError(subject, quoted(a) + " " + problem);
        return out;
    }

    const std::size_t size = scalar_size(a.type);
    if (count > std::numeric_limits<std::uint64_t>::max() / size)
        throw InputError(subject, quoted(a) + ": its size overflows");
    const std::uint64_t bytes = std::uint64_t{count} * size;

    std::optional<ByteSource> src;
    if (a.format == VtkXmlArray::Format::Binary) {
        src.emplace(Base64Reader(a.text));
    } else {
        if (a.offset > enc.appended.size())
            throw InputError(subject, quoted(a) + ": its offset " + std::to_string(a.offset) +
                                          " lies beyond the appended data (" + std::to_string(enc.appended.size()) +
                                          " bytes)");
        const std::string_view rest = enc.appended.substr(static_cast<std::size_t>(a.offset));
        if (enc.appended_base64) src.emplace(Base64Reader(rest));
        else src.emplace(rest);
    }
    std::vector<char> storage;
    const std::string_view payload = binary_payload(*src, enc, a, bytes, subject, storage);
    out.resize(count);
    const std::string problem = convert_bytes(a.type, payload.data(), count, enc.big_endian, out.data());
    if (!problem.empty()) throw InputError(subject, quoted(a) + " " + problem);
    return out;
}

template std::vector<double> decode_array(const VtkXmlArray&, const VtkXmlEncoding&, std::size_t, const std::string&);
template std::vector<float> decode_array(const VtkXmlArray&, const VtkXmlEncoding&, std::size_t, const std::string&);
template std::vector<std::int64_t> decode_array(const VtkXmlArray&, const VtkXmlEncoding&, std::size_t,
                                                const std::string&);

}  // namespace cylacc
