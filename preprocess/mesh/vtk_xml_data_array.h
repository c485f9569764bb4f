#pragma once
// One <DataArray> of a VTK XML file and its decoding (VTK file-formats documentation,
// "XML File Formats"; compressed blocks per vtkXMLDataParser):
//
//   ascii     whitespace-separated numbers in the element text
//   binary    base64 in the element text: header + data
//   appended  bytes at `offset` after the '_' that opens <AppendedData>, raw or base64
//
// header, uncompressed:  [byte count of the data]
// header, zlib:          [block count n][block size][size of the last block, 0 = full]
//                        [compressed size of block 1] ... [compressed size of block n]
//
// Header words are UInt32 or UInt64 (`header_type`), and they and the values are in the file's
// `byte_order`. Nothing is allocated from a declared size before the bytes that could hold it
// are known to exist (zlib cannot expand a block more than 1032 times).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <pugixml.hpp>

#include "preprocess/mesh/vtk_scalar.h"

namespace cylacc {

// How the arrays of one VTK XML file are stored; the attributes of <VTKFile> and <AppendedData>.
struct VtkXmlEncoding {
    bool big_endian = false;
    bool header64 = false;          // header_type="UInt64"
    bool zlib = false;              // compressor="vtkZLibDataCompressor"
    std::string_view appended;      // from just after the '_' to the end of the appended data
    bool appended_base64 = false;   // <AppendedData encoding="base64">
};

struct VtkXmlArray {
    enum class Format { Ascii, Binary, Appended };
    std::string name;
    VtkScalarType type = VtkScalarType::Float32;
    std::size_t components = 1;
    Format format = Format::Ascii;
    std::string_view text;          // element text, for ascii and binary
    std::uint64_t offset = 0;       // for appended
};

// Reads the attributes of a <DataArray>; throws InputError(subject, ...) on bad ones.
VtkXmlArray parse_data_array(const pugi::xml_node& node, const std::string& subject);

// Decodes exactly `count` values (tuples times components) converted to T, which is double,
// float or std::int64_t; an int64 result requires an integer array. Throws InputError naming
// the array when the data is short, long, malformed or does not decompress.
template <class T>
std::vector<T> decode_array(const VtkXmlArray& array, const VtkXmlEncoding& encoding, std::size_t count,
                            const std::string& subject);

extern template std::vector<double> decode_array(const VtkXmlArray&, const VtkXmlEncoding&, std::size_t,
                                                 const std::string&);
extern template std::vector<float> decode_array(const VtkXmlArray&, const VtkXmlEncoding&, std::size_t,
                                                const std::string&);
extern template std::vector<std::int64_t> decode_array(const VtkXmlArray&, const VtkXmlEncoding&, std::size_t,
                                                       const std::string&);

}  // namespace cylacc
