#pragma once
// Internal to io/vtk_xml_reader*.cpp: decoding the values of one VTK XML <DataArray>, whatever
// its format (ascii; binary = base64 inline; appended = raw or base64 bytes at an offset), header
// type, byte order and compressor (vtkZLibDataCompressor, vtkLZ4DataCompressor).
//
// Binary layouts, as vtkXMLWriter writes them (checked against ParaView 5.11's VTK 9.2):
// - uncompressed: one header integer (the byte count) then the values; inline, header and
//   values are base64-encoded together;
// - compressed: header integers [number of blocks, block size, size of the last block (0: a
//   full block), compressed size of each block], then the compressed blocks one after another;
//   inline and appended-base64, the header and the blocks are base64-encoded separately, each
//   with its own padding. The base64 decoder here reads any such concatenation.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace bubbles::io::vtk_xml_detail {

/// The numeric value types of VTK XML data arrays (the `type` attribute).
enum class ScalarType { int8, uint8, int16, uint16, int32, uint32, int64, uint64, float32, float64 };

/// The type named `name` ("Float32", "UInt8", ...), or nullopt.
std::optional<ScalarType> scalar_type(std::string_view name);
/// Bytes per value.
int scalar_size(ScalarType type);
bool is_float(ScalarType type);

enum class Compressor { none, zlib, lz4 };

/// How binary data is laid out in one file (from the <VTKFile> attributes).
struct BinaryLayout {
  bool big_endian = false;  ///< byte_order="BigEndian"
  int header_bytes = 4;     ///< header_type UInt32 (4) or UInt64 (8)
  Compressor compressor = Compressor::none;
  /// Bound on the decompressed size of one array: beyond this floor, no more than
  /// kMaxInflationRatio times its compressed bytes (the guard of io/file_bytes.cpp).
  std::uint64_t max_bytes = std::uint64_t{1} << 34;
};

/// Decompressed data may grow to kMaxInflationRatio times its compressed size, beyond a floor of
/// kInflationFloorBytes that any array may fill (the same figures as the gzip limit).
constexpr std::uint64_t kMaxInflationRatio = 256;
constexpr std::uint64_t kInflationFloorBytes = std::uint64_t{64} << 20;

/// Where the encoded bytes of one array are: a raw range of the file or base64 text.
/// `file_offset` is the file position of `bytes[0]` when known (appended data), used in messages.
struct EncodedData {
  std::string_view bytes;
  bool base64 = false;
  std::optional<std::uint64_t> file_offset;
};

/// Decodes `count` values of `type` from binary data. Every failure throws IoError whose message
/// is `context + ": " + what` (with the byte offset in the file, when known): bad base64,
/// truncated data, a header whose sizes do not match `count` values or the data present, a
/// compressed block that does not inflate to its declared size, inflation beyond the bound.
/// Sizes are checked against the data present before anything is allocated.
std::vector<double> decode_binary(const EncodedData& data, const BinaryLayout& layout,
                                  ScalarType type, std::uint64_t count,
                                  const std::string& context);

/// Decodes `count` whitespace-separated numbers of `type` from ASCII text (a Float32 value is
/// rounded to float, as binary data would give; integer types take integers only). Throws
/// IoError (`context + ": " + what`) for a bad number, too few or too many values.
std::vector<double> decode_ascii(std::string_view text, ScalarType type, std::uint64_t count,
                                 const std::string& context);

}  // namespace bubbles::io::vtk_xml_detail
