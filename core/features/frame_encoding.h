// How one frame is stored (sql/schema.sql): the raw channel row as a tagged
// little-endian blob, and the bone vectors as 33 little-endian float32. Kept
// free of SQLite so that parser threads can encode while one thread writes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "features/body_frame.h"

namespace posesketch {

// The tag byte that starts a channel blob. 4 and 8: every value as a
// little-endian float32 or float64. 1: fixed-point decimal, for rows written
// with a fixed number of decimals ("11.077051 -0.564972 0.000000"), which
// float32 cannot hold and float64 holds wastefully: a byte d (0..9), then per
// value a LEB128 varint of (|m| << 1) | sign, the value being ±(|m| / 10^d)
// divided in double precision (so "-0.000000" keeps its sign).
constexpr std::uint8_t kChannelsDecimal = 1;
constexpr std::uint8_t kChannelsFloat32 = 4;
constexpr std::uint8_t kChannelsFloat64 = 8;
constexpr int kMostDecimals = 9;

// r.xyz, then bone 0..9 .xyz.
constexpr int kVectorFloatCount = 3 + 3 * kBoneCount;
constexpr std::size_t kVectorBlobSize = 4 * kVectorFloatCount;

// True when v may be stored as a float32: the shortest text of (float)v parses
// back, as a double, to exactly v. That holds for every value a file writes
// with up to six significant digits, although such a value ("1.23456") is
// rarely a float itself; decoding therefore goes through that shortest text.
bool survives_float32(double v);

// Replaces out with the blob of one frame row: the smallest of the decimal
// form (when every value has one with at most kMostDecimals decimals) and
// float32 (when every value survives it), else float64. Every form reads
// back exactly.
void encode_channels(const double* values, int count, std::string& out);
// The same blob appended to out.
void append_channels(const double* values, int count, std::string& out);

// The values of a channel blob, exactly as they were encoded. Throws
// std::invalid_argument when the blob is not one (unknown tag, bad length).
std::vector<double> decode_channels(const void* blob, std::size_t size);

// Writes kVectorBlobSize bytes.
void encode_vectors(const BoneFrame& frame, unsigned char* out);
// Throws std::invalid_argument when size is not kVectorBlobSize.
BoneFrame decode_vectors(const void* blob, std::size_t size);

// A segment's direction cells (Segment::directions) as segments.directions
// stores them: each a little-endian uint16.
void encode_direction_cells(const std::vector<std::uint16_t>& cells, std::vector<unsigned char>& out);
// The same blob added at the end of out.
void append_direction_cells(const std::vector<std::uint16_t>& cells, std::vector<unsigned char>& out);
// Replaces out with the cells of such a blob. Throws std::invalid_argument
// for an odd size.
void decode_direction_cells(const void* blob, std::size_t size, std::vector<std::uint16_t>& out);

// The little-endian float32 stored at p (4 bytes).
float read_float32_le(const unsigned char* p);

}  // namespace posesketch
