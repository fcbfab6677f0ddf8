#include "features/frame_encoding.h"

#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace posesketch {

namespace {

// Every power of ten a double holds exactly; the fast test below divides by
// them, so that each result is one correctly rounded operation.
constexpr double kExactPowersOfTen[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                        1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                        1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
constexpr int kLargestExactPower = 22;

std::uint64_t bits_of(double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
}

// The definition itself, through the shortest text.
bool survives_float32_by_text(double v) {
    if (!std::isfinite(v)) return false;
    const float f = static_cast<float>(v);
    if (!std::isfinite(f)) return false;
    char text[32];
    const auto written = std::to_chars(text, text + sizeof text, f);
    if (written.ec != std::errc()) return false;
    double back = 0.0;
    const auto parsed = std::from_chars(text, written.ptr, back);
    return parsed.ec == std::errc() && bits_of(back) == bits_of(v);
}

void put_u32(unsigned char* p, std::uint32_t x) {
    p[0] = static_cast<unsigned char>(x);
    p[1] = static_cast<unsigned char>(x >> 8);
    p[2] = static_cast<unsigned char>(x >> 16);
    p[3] = static_cast<unsigned char>(x >> 24);
}

void put_u64(unsigned char* p, std::uint64_t x) {
    put_u32(p, static_cast<std::uint32_t>(x));
    put_u32(p + 4, static_cast<std::uint32_t>(x >> 32));
}

std::uint32_t get_u32(const unsigned char* p) {
    return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
           std::uint32_t(p[3]) << 24;
}

std::uint64_t get_u64(const unsigned char* p) {
    return std::uint64_t(get_u32(p)) | std::uint64_t(get_u32(p + 4)) << 32;
}

void put_float(unsigned char* p, float f) {
    std::uint32_t x;
    std::memcpy(&x, &f, sizeof x);
    put_u32(p, x);
}

// A tag-4 value back as the double its shortest text means.
double float32_value(float f) {
    char text[32];
    const auto written = std::to_chars(text, text + sizeof text, f);
    double back = 0.0;
    std::from_chars(text, written.ptr, back);
    return back;
}

// A tag-1 blob after its tag: the decimals byte, then the varints.
std::vector<double> decode_decimal(const unsigned char* p, std::size_t size) {
    if (size == 0) throw std::invalid_argument("channel blob: decimal form without its decimals byte");
    const int decimals = p[0];
    if (decimals > kMostDecimals)
        throw std::invalid_argument("channel blob: " + std::to_string(decimals) + " decimals, at most " +
                                    std::to_string(kMostDecimals));
    std::vector<double> values;
    const unsigned char* end = p + size;
    for (++p; p < end;) {
        std::uint64_t x = 0;
        int shift = 0;
        for (;;) {
            if (p == end || shift > 56) throw std::invalid_argument("channel blob: truncated or overlong varint");
            const unsigned char byte = *p++;
            x |= std::uint64_t(byte & 0x7f) << shift;
            shift += 7;
            if (!(byte & 0x80)) break;
        }
        const std::uint64_t magnitude = x >> 1;
        if (magnitude >= (std::uint64_t(1) << 53)) throw std::invalid_argument("channel blob: decimal value too large");
        const double a = static_cast<double>(magnitude) / kExactPowersOfTen[decimals];
        values.push_back(x & 1 ? -a : a);
    }
    return values;
}

}  // namespace

// The text test costs about 100 ns a value, too slow for every value of every
// frame. The fast test proves the same answer for the common case, a value
// that is the double nearest some decimal D of at most six significant digits:
// - D's six digits fit a float: two such decimals differ by at least 1e-6 of
//   their size, a float's rounding interval spans at most 2^-23 of it, so D is
//   the only decimal of six digits or fewer in the interval of
//   f = round_float(D), and thus f's shortest text;
// - (float)v is that f unless v lies exactly halfway between two floats (then
//   rounding v and rounding D may differ), so halfway values take the slow path;
// - below 1e7 no other decimal of equally many characters (an integer in
//   fixed notation) fits in f's interval, so the shortest text is D's;
// - normal floats only, where the 2^-23 bound holds.
// Anything else, or a fast test that fails, is decided by the text test.
bool survives_float32(double v) {
    if (v == 0.0) return true;  // "0" and "-0" read back with their sign
    const double a = std::fabs(v);
    if (!(a >= static_cast<double>(FLT_MIN) && a < 1e7)) return survives_float32_by_text(v);
    // Halfway between two floats: the 29 bits a float drops are exactly 1000...0.
    constexpr std::uint64_t kDroppedBits = (std::uint64_t(1) << 29) - 1;
    constexpr std::uint64_t kHalfway = std::uint64_t(1) << 28;
    if ((bits_of(a) & kDroppedBits) == kHalfway) return survives_float32_by_text(v);

    // a lies in [2^e, 2^(e+1)) (a normal double). floor(e * log10(2)), by an
    // integer multiply and an arithmetic shift, is at most log10(a), so
    // a * 10^(5 - decimal) lies in [1e5, 2.1e6). An estimate only: the test
    // below is exact whatever digits it tries.
    const int e = static_cast<int>(bits_of(a) >> 52) - 1023;
    const int decimal = (e * 78913) >> 18;  // 78913 / 2^18 = 0.3010299...
    int scale = 5 - decimal;
    for (int attempt = 0; attempt < 2; ++attempt, --scale) {
        if (scale > kLargestExactPower || scale < -kLargestExactPower) break;
        const double scaled = scale >= 0 ? a * kExactPowersOfTen[scale] : a / kExactPowersOfTen[-scale];
        // Rounded to the nearest integer (half up): scaled < 2.2e6, far inside int64.
        const double digits = static_cast<double>(static_cast<std::int64_t>(scaled + 0.5));
        if (digits >= 1e6) continue;  // seven digits: one place fewer
        const double nearest =
            scale >= 0 ? digits / kExactPowersOfTen[scale] : digits * kExactPowersOfTen[-scale];
        if (nearest == a) return true;
        break;
    }
    return survives_float32_by_text(v);
}

namespace {

constexpr double kTwoTo53 = 9007199254740992.0;

// |v| == magnitude / 10^decimals, as the decoder divides, for an integer
// magnitude below 2^53.
bool decimal_magnitude(double v, int decimals, std::uint64_t& magnitude) {
    const double a = std::fabs(v);
    const double scaled = a * kExactPowersOfTen[decimals];
    if (!(scaled < kTwoTo53)) return false;  // too large, or not finite
    // Rounded half up; a candidate only, the division below decides.
    const auto digits = static_cast<std::uint64_t>(scaled + 0.5);
    if (static_cast<double>(digits) / kExactPowersOfTen[decimals] != a) return false;
    magnitude = digits;
    return true;
}

std::uint64_t signed_magnitude(std::uint64_t magnitude, double v) {
    return magnitude << 1 | (std::signbit(v) ? 1u : 0u);
}

// The fewest decimals every value of the row has, and each value's signed
// magnitude at that many. Once a value needs more decimals, the earlier ones
// have them too (the same rational number, only scaled), so only those before
// the last increase are computed again.
bool decimal_form(const double* values, int count, int& decimals, std::vector<std::uint64_t>& digits) {
    decimals = 0;
    digits.resize(count < 0 ? 0 : static_cast<std::size_t>(count));
    int settled_from = 0;
    for (int i = 0; i < count; ++i) {
        std::uint64_t magnitude = 0;
        while (!decimal_magnitude(values[i], decimals, magnitude)) {
            if (++decimals > kMostDecimals) return false;
            settled_from = i;
        }
        digits[i] = signed_magnitude(magnitude, values[i]);
    }
    for (int i = 0; i < settled_from; ++i) {
        std::uint64_t magnitude = 0;
        if (!decimal_magnitude(values[i], decimals, magnitude)) return false;
        digits[i] = signed_magnitude(magnitude, values[i]);
    }
    return true;
}

}  // namespace

namespace {

// Appends the decimal blob and returns its size. Written into a scratch
// buffer first: sized to out for the longest varints, out would be filled
// with zeros three times longer than the blob for every row.
std::size_t write_decimal(const std::vector<std::uint64_t>& digits, int decimals, std::string& out) {
    constexpr std::size_t kLongestVarint = 10;
    thread_local std::vector<unsigned char> scratch;  // grows to the longest row, never shrinks
    if (scratch.size() < 2 + kLongestVarint * digits.size()) scratch.resize(2 + kLongestVarint * digits.size());
    unsigned char* const first = scratch.data();
    unsigned char* p = first;
    *p++ = kChannelsDecimal;
    *p++ = static_cast<unsigned char>(decimals);
    for (std::uint64_t x : digits) {
        for (; x >= 0x80; x >>= 7) *p++ = static_cast<unsigned char>(x | 0x80);
        *p++ = static_cast<unsigned char>(x);
    }
    const std::size_t size = static_cast<std::size_t>(p - first);
    out.append(reinterpret_cast<const char*>(first), size);
    return size;
}

void write_floats(const double* values, std::size_t n, bool narrow, std::string& out) {
    const std::size_t width = narrow ? 4 : 8;
    const std::size_t start = out.size();
    out.resize(start + 1 + width * n);
    auto* p = reinterpret_cast<unsigned char*>(out.data()) + start;
    *p++ = narrow ? kChannelsFloat32 : kChannelsFloat64;
    for (std::size_t i = 0; i < n; ++i, p += width) {
        if (narrow)
            put_float(p, static_cast<float>(values[i]));
        else
            put_u64(p, bits_of(values[i]));
    }
}

}  // namespace

void encode_channels(const double* values, int count, std::string& out) {
    out.clear();
    append_channels(values, count, out);
}

void append_channels(const double* values, int count, std::string& out) {
    const std::size_t n = count < 0 ? 0 : static_cast<std::size_t>(count);
    // Reused by every row this thread encodes.
    thread_local std::vector<std::uint64_t> digits;
    int decimals = 0;
    const std::size_t start = out.size();
    std::size_t decimal_size = 0;
    // The decimal test is the cheaper one, so float32 is only tried when the
    // decimal blob is no smaller.
    if (decimal_form(values, count, decimals, digits)) {
        decimal_size = write_decimal(digits, decimals, out);
        if (decimal_size < 1 + 4 * n) return;
    }
    bool narrow = true;
    for (std::size_t i = 0; i < n && narrow; ++i) narrow = survives_float32(values[i]);
    if (!narrow && decimal_size != 0 && decimal_size < 1 + 8 * n) return;  // the decimal blob stays
    out.resize(start);
    write_floats(values, n, narrow, out);
}

std::vector<double> decode_channels(const void* blob, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(blob);
    if (size == 0 || p == nullptr) throw std::invalid_argument("channel blob: empty (expected a tag byte)");
    const unsigned tag = p[0];
    if (tag == kChannelsDecimal) return decode_decimal(p + 1, size - 1);
    if (tag != kChannelsFloat32 && tag != kChannelsFloat64)
        throw std::invalid_argument("channel blob: unknown tag " + std::to_string(tag) +
                                    " (expected 1 for decimal, 4 for float32 or 8 for float64)");
    if ((size - 1) % tag != 0)
        throw std::invalid_argument("channel blob: " + std::to_string(size - 1) +
                                    " value bytes is not a multiple of " + std::to_string(tag));
    std::vector<double> values((size - 1) / tag);
    ++p;
    for (std::size_t i = 0; i < values.size(); ++i, p += tag) {
        if (tag == kChannelsFloat32) {
            values[i] = float32_value(read_float32_le(p));
        } else {
            const std::uint64_t x = get_u64(p);
            std::memcpy(&values[i], &x, sizeof x);
        }
    }
    return values;
}

void encode_vectors(const BoneFrame& frame, unsigned char* out) {
    for (int axis = 0; axis < 3; ++axis) put_float(out + 4 * axis, frame.root_vector[axis]);
    for (int b = 0; b < kBoneCount; ++b)
        for (int axis = 0; axis < 3; ++axis) put_float(out + 4 * (3 + 3 * b + axis), frame.bones[b][axis]);
}

BoneFrame decode_vectors(const void* blob, std::size_t size) {
    if (size != kVectorBlobSize || blob == nullptr)
        throw std::invalid_argument("vector blob: " + std::to_string(size) + " bytes, expected " +
                                    std::to_string(kVectorBlobSize) + " (33 float32)");
    const auto* p = static_cast<const unsigned char*>(blob);
    BoneFrame frame;
    for (int axis = 0; axis < 3; ++axis) frame.root_vector[axis] = read_float32_le(p + 4 * axis);
    for (int b = 0; b < kBoneCount; ++b)
        for (int axis = 0; axis < 3; ++axis) frame.bones[b][axis] = read_float32_le(p + 4 * (3 + 3 * b + axis));
    // An import stores finite vectors only; anything else was written by hand.
    for (int i = 0; i < 33; ++i) {
        const float v = read_float32_le(p + 4 * i);
        if (!std::isfinite(v))
            throw std::invalid_argument("vector blob: float " + std::to_string(i) + " is not finite (" +
                                        std::to_string(v) + ")");
    }
    return frame;
}

float read_float32_le(const unsigned char* p) {
    const std::uint32_t x = get_u32(p);
    float f;
    std::memcpy(&f, &x, sizeof f);
    return f;
}

void encode_direction_cells(const std::vector<std::uint16_t>& cells, std::vector<unsigned char>& out) {
    out.clear();
    append_direction_cells(cells, out);
}

void append_direction_cells(const std::vector<std::uint16_t>& cells, std::vector<unsigned char>& out) {
    const std::size_t at = out.size();
    out.resize(at + 2 * cells.size());
    unsigned char* p = out.data() + at;
    for (std::size_t i = 0; i < cells.size(); ++i) {
        p[2 * i] = static_cast<unsigned char>(cells[i] & 0xFF);
        p[2 * i + 1] = static_cast<unsigned char>(cells[i] >> 8);
    }
}

void decode_direction_cells(const void* blob, std::size_t size, std::vector<std::uint16_t>& out) {
    if (size % 2 != 0)
        throw std::invalid_argument("direction cells blob of " + std::to_string(size) + " bytes (must be even)");
    const auto* p = static_cast<const unsigned char*>(blob);
    out.resize(size / 2);
    for (std::size_t i = 0; i < out.size(); ++i)
        out[i] = static_cast<std::uint16_t>(p[2 * i] | (p[2 * i + 1] << 8));
}

}  // namespace posesketch
