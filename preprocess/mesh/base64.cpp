#include "preprocess/mesh/base64.h"

#include <algorithm>
#include <array>
#include <cstdint>

namespace cylacc {
namespace {

constexpr std::uint8_t kWhitespace = 64;
constexpr std::uint8_t kPad = 65;
constexpr std::uint8_t kInvalid = 255;

constexpr std::array<std::uint8_t, 256> make_table() {
    std::array<std::uint8_t, 256> t{};
    for (auto& v : t) v = kInvalid;
    const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (std::uint8_t i = 0; i < 64; ++i) t[static_cast<unsigned char>(alphabet[i])] = i;
    t[' '] = t['\t'] = t['\n'] = t['\r'] = kWhitespace;
    t['='] = kPad;
    return t;
}
constexpr std::array<std::uint8_t, 256> kTable = make_table();

std::string describe(char c, std::size_t offset) {
    const auto u = static_cast<unsigned char>(c);
    std::string s = "invalid base64 character ";
    if (u >= 0x20 && u < 0x7f)
        s += std::string("'") + c + "'";
    else
        s += "byte " + std::to_string(u);
    return s + " at offset " + std::to_string(offset) + " of the encoded data";
}

}  // namespace

bool Base64Reader::decode_quantum() {
    std::uint8_t q[4];
    int n = 0;
    int pads = 0;
    while (n < 4) {
        if (pos_ >= text_.size()) {
            if (n != 0) error_ = "base64 data ends inside a 4-character group";
            return false;
        }
        const char c = text_[pos_];
        const std::uint8_t v = kTable[static_cast<unsigned char>(c)];
        if (v == kWhitespace) {
            ++pos_;
            continue;
        }
        if (v == kInvalid || (v == kPad && n < 2) || (v < 64 && pads > 0)) {
            error_ = describe(c, pos_);
            return false;
        }
        ++pos_;
        if (v == kPad) {
            ++pads;
            q[n++] = 0;
        } else {
            q[n++] = v;
        }
    }
    const std::uint32_t bits = (std::uint32_t{q[0]} << 18) | (std::uint32_t{q[1]} << 12) |
                               (std::uint32_t{q[2]} << 6) | std::uint32_t{q[3]};
    pending_[0] = static_cast<unsigned char>(bits >> 16);
    pending_[1] = static_cast<unsigned char>(bits >> 8);
    pending_[2] = static_cast<unsigned char>(bits);
    pending_pos_ = 0;
    pending_count_ = static_cast<std::size_t>(3 - pads);
    return true;
}

std::size_t Base64Reader::read(void* out, std::size_t size) {
    auto* dst = static_cast<unsigned char*>(out);
    std::size_t done = 0;
    for (;;) {
        while (pending_count_ > 0 && done < size) {
            dst[done++] = pending_[pending_pos_++];
            --pending_count_;
        }
        if (done == size || !error_.empty()) return done;
        // Fast path: whole unpadded groups without whitespace, three bytes at a time.
        const char* p = text_.data() + pos_;
        const std::size_t groups = std::min((text_.size() - pos_) / 4, (size - done) / 3);
        std::size_t g = 0;
        for (; g < groups; ++g, p += 4) {
            const std::uint8_t a = kTable[static_cast<unsigned char>(p[0])];
            const std::uint8_t b = kTable[static_cast<unsigned char>(p[1])];
            const std::uint8_t c = kTable[static_cast<unsigned char>(p[2])];
            const std::uint8_t d = kTable[static_cast<unsigned char>(p[3])];
            if ((a | b | c | d) >= 64) break;
            const std::uint32_t bits = (std::uint32_t{a} << 18) | (std::uint32_t{b} << 12) |
                                       (std::uint32_t{c} << 6) | std::uint32_t{d};
            dst[done] = static_cast<unsigned char>(bits >> 16);
            dst[done + 1] = static_cast<unsigned char>(bits >> 8);
            dst[done + 2] = static_cast<unsigned char>(bits);
            done += 3;
        }
        pos_ += g * 4;
        if (done == size) return done;
        if (!decode_quantum()) return done;
    }
}

}  // namespace cylacc
