#pragma once
// Base64 decoding for VTK XML binary data (RFC 4648 alphabet, whitespace ignored).
//
// VTK writes the block header and the data of one array either as a single base64 stream or as
// separately padded streams one after the other (meshio does the latter, and VTK's own writer
// pads the header of compressed arrays separately). Decoding padded quanta as "end of one chunk,
// the next may follow" reads both layouts as one byte sequence, so callers never need to know.
#include <cstddef>
#include <string>
#include <string_view>

namespace cylacc {

class Base64Reader {
public:
    explicit Base64Reader(std::string_view text) : text_(text) {}

    // Decodes up to `size` bytes into `out` and returns how many it produced. Fewer than
    // `size` means the text ended first; a character outside the alphabet, or a padding
    // character in the wrong place, sets error() and stops.
    std::size_t read(void* out, std::size_t size);

    // An upper bound on the bytes still decodable, for checking a declared size before
    // allocating for it.
    std::size_t max_remaining() const { return (text_.size() - pos_) / 4 * 3 + 3 + pending_count_; }

    const std::string& error() const { return error_; }

private:
    bool decode_quantum();  // refills pending_ from the next four significant characters

    std::string_view text_;
    std::size_t pos_ = 0;
    unsigned char pending_[3] = {};
    std::size_t pending_pos_ = 0;
    std::size_t pending_count_ = 0;
    std::string error_;
};

}  // namespace cylacc
