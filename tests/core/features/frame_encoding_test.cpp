#include "features/frame_encoding.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace posesketch {
namespace {

// The rule, computed independently of the library: find the fewest
// significant digits (printf's correctly rounded %.*g) that read back as the
// same float, then read that text as a double. From 2^24 up, where floats are
// integers, the shortest text std::to_chars writes can be the float's exact
// integer in fixed notation instead (as short, and closer), so there the
// reference is to_chars itself.
bool reference_survives(double v) {
    const float f = static_cast<float>(v);
    if (!std::isfinite(f)) return false;
    if (std::fabs(f) >= 16777216.0f) {
        char text[64];
        const auto written = std::to_chars(text, text + sizeof text, f);
        double back = 0.0;
        std::from_chars(text, written.ptr, back);
        return back == v;
    }
    char text[64];
    for (int digits = 1; digits <= 9; ++digits) {
        std::snprintf(text, sizeof text, "%.*g", digits, static_cast<double>(f));
        if (std::strtof(text, nullptr) == f) break;
    }
    const double back = std::strtod(text, nullptr);
    return std::memcmp(&back, &v, sizeof v) == 0;
}

double parse(const char* text) { return std::strtod(text, nullptr); }

TEST(SurvivesFloat32, HandWorkedValues) {
    EXPECT_TRUE(survives_float32(0.0));
    EXPECT_TRUE(survives_float32(-0.0));
    EXPECT_TRUE(survives_float32(parse("93.523")));
    EXPECT_TRUE(survives_float32(parse("-2.47945e-15")));
    EXPECT_TRUE(survives_float32(parse("0.1")));
    EXPECT_TRUE(survives_float32(parse("90")));
    EXPECT_TRUE(survives_float32(parse("0.000005")));
    // The float nearest 0.1 is not 0.1: its shortest text "0.1" reads back as
    // the double 0.1, which differs from it.
    EXPECT_FALSE(survives_float32(static_cast<double>(0.1f)));
    EXPECT_FALSE(survives_float32(parse("179.923309")));  // nine digits
    // Eight digits often still fit: here no shorter text lies closer.
    EXPECT_TRUE(survives_float32(parse("-12.077595")));
    // Above 2^24 the shortest text is the float's integer: 54805928, not 5.480593e+07.
    EXPECT_FALSE(survives_float32(parse("-54805930")));
    EXPECT_FALSE(survives_float32(parse("16777217")));     // not a float, 2^24 + 1
    EXPECT_TRUE(survives_float32(parse("16777216")));
    // Exactly halfway between the floats 1 and 1 + 2^-23: rounds to 1.
    EXPECT_FALSE(survives_float32(1.0 + std::ldexp(1.0, -24)));
    EXPECT_FALSE(survives_float32(1e300));
    EXPECT_FALSE(survives_float32(std::nan("")));
    EXPECT_FALSE(survives_float32(HUGE_VAL));
}

TEST(SurvivesFloat32, AgreesWithTheDefinitionOnDecimalsOfEveryLength) {
    std::mt19937_64 rng(12345);
    std::uniform_int_distribution<int> digits(1, 10), exponent(-40, 40), sign(0, 1);
    char text[64];
    for (int i = 0; i < 200000; ++i) {
        const int n = digits(rng);
        std::uniform_int_distribution<long long> mantissa(1, static_cast<long long>(std::pow(10.0, n)) - 1);
        std::snprintf(text, sizeof text, "%s%llde%d", sign(rng) ? "-" : "", mantissa(rng), exponent(rng));
        const double v = parse(text);
        ASSERT_EQ(survives_float32(v), reference_survives(v)) << text;
    }
}

TEST(SurvivesFloat32, AgreesWithTheDefinitionNearFloatsAndHalfways) {
    std::mt19937 rng(7);
    std::uniform_int_distribution<std::uint32_t> bits(0, 0x7f7fffffu);
    for (int i = 0; i < 200000; ++i) {
        std::uint32_t b = bits(rng);
        float f;
        std::memcpy(&f, &b, sizeof f);
        const double exact = f;
        const double up = std::nextafter(static_cast<double>(std::nextafter(f, HUGE_VALF)), 0.0);
        const double halfway = (exact + static_cast<double>(std::nextafter(f, HUGE_VALF))) / 2;
        for (double v : {exact, up, halfway, std::nextafter(exact, 0.0), -exact}) {
            ASSERT_EQ(survives_float32(v), reference_survives(v)) << v;
        }
    }
}

TEST(SurvivesFloat32, AgreesOnValuesAsBvhFilesWriteThem) {
    std::mt19937 rng(99);
    std::uniform_real_distribution<double> angle(-360.0, 360.0);
    char text[64];
    for (const char* format : {"%.6f", "%.4f", "%g", "%.7g", "%.8g"}) {
        for (int i = 0; i < 40000; ++i) {
            std::snprintf(text, sizeof text, format, angle(rng));
            const double v = parse(text);
            ASSERT_EQ(survives_float32(v), reference_survives(v)) << text;
        }
    }
}

TEST(EncodeChannels, SixDigitRowIsFloat32AndReadsBackExactly) {
    const std::vector<double> row = {parse("-0.53398"), parse("93.523"), parse("-9.02016"), parse("5.1072e-06"),
                                     0.0, -0.0, parse("90")};
    std::string blob;
    encode_channels(row.data(), static_cast<int>(row.size()), blob);
    ASSERT_EQ(blob.size(), 1 + 4 * row.size());
    EXPECT_EQ(static_cast<unsigned char>(blob[0]), kChannelsFloat32);
    const auto back = decode_channels(blob.data(), blob.size());
    ASSERT_EQ(back.size(), row.size());
    for (std::size_t i = 0; i < row.size(); ++i)
        EXPECT_EQ(std::memcmp(&back[i], &row[i], sizeof(double)), 0) << i << ": " << back[i];
}

TEST(EncodeChannels, TooManyDigitsForBothOtherFormsMakesTheRowFloat64) {
    // Ten decimals is beyond the decimal form, nine digits beyond float32.
    const std::vector<double> row = {parse("1.5"), parse("-0.1234567891"), parse("0.25")};
    std::string blob;
    encode_channels(row.data(), 3, blob);
    ASSERT_EQ(blob.size(), 1u + 8 * 3);
    EXPECT_EQ(static_cast<unsigned char>(blob[0]), kChannelsFloat64);
    // Little-endian IEEE double: 1.5 is 0x3FF8000000000000.
    const unsigned char one_and_half[8] = {0, 0, 0, 0, 0, 0, 0xF8, 0x3F};
    EXPECT_EQ(std::memcmp(blob.data() + 1, one_and_half, 8), 0);
    EXPECT_EQ(decode_channels(blob.data(), blob.size()), row);
}

TEST(EncodeChannels, Float32IsLittleEndian) {
    // No decimal form (fourteen decimals): float32, whose 1.5e-12 the test
    // takes from the compiler's own conversion.
    const double value = parse("1.5e-12");
    std::string blob;
    encode_channels(&value, 1, blob);
    ASSERT_EQ(blob.size(), 5u);
    EXPECT_EQ(static_cast<unsigned char>(blob[0]), kChannelsFloat32);
    const float f = 1.5e-12f;
    std::uint32_t bits;
    std::memcpy(&bits, &f, 4);
    const unsigned char expected[4] = {static_cast<unsigned char>(bits), static_cast<unsigned char>(bits >> 8),
                                       static_cast<unsigned char>(bits >> 16), static_cast<unsigned char>(bits >> 24)};
    EXPECT_EQ(std::memcmp(blob.data() + 1, expected, 4), 0);
    EXPECT_EQ(decode_channels(blob.data(), blob.size()), std::vector<double>{value});
}

TEST(EncodeChannels, FixedDecimalsMakeTheCompactDecimalForm) {
    // As CMU's MotionBuilder files write them: six decimals, up to nine digits.
    const std::vector<double> row = {parse("11.077051"), parse("-0.564972"), parse("0.000000"), parse("-0.000000"),
                                     parse("-1.065199")};
    std::string blob;
    encode_channels(row.data(), static_cast<int>(row.size()), blob);
    // Tag, 6 decimals, then varints of |m| << 1 | sign: 4 + 3 + 1 + 1 + 4 bytes.
    ASSERT_EQ(blob.size(), 2u + 13);
    EXPECT_EQ(static_cast<unsigned char>(blob[0]), kChannelsDecimal);
    EXPECT_EQ(static_cast<unsigned char>(blob[1]), 6);
    // 11077051 << 1 = 22154102 as LEB128, low seven bits first.
    const unsigned char first[4] = {0xF6, 0x96, 0xC8, 0x0A};
    EXPECT_EQ(std::memcmp(blob.data() + 2, first, 4), 0);
    EXPECT_EQ(static_cast<unsigned char>(blob[9]), 0);   // 0.000000
    EXPECT_EQ(static_cast<unsigned char>(blob[10]), 1);  // -0.000000 keeps its sign
    const auto back = decode_channels(blob.data(), blob.size());
    ASSERT_EQ(back.size(), row.size());
    EXPECT_EQ(std::memcmp(back.data(), row.data(), row.size() * sizeof(double)), 0);
    EXPECT_TRUE(std::signbit(back[3]));
}

TEST(EncodeChannels, DecimalsAreTheFewestTheRowNeeds) {
    const std::vector<double> row = {parse("5.2300"), parse("24.3627"), parse("-0.5"), parse("90")};
    std::string blob;
    encode_channels(row.data(), 4, blob);
    ASSERT_EQ(static_cast<unsigned char>(blob[0]), kChannelsDecimal);
    EXPECT_EQ(static_cast<unsigned char>(blob[1]), 4);
    EXPECT_EQ(decode_channels(blob.data(), blob.size()), row);
}

TEST(EncodeChannels, DecimalFormOnlyWhenSmallerThanFloat32) {
    // Both fit float32; as decimals they need 9 places and large integers.
    const std::vector<double> row = {parse("123.456"), parse("0.000123456")};
    std::string blob;
    encode_channels(row.data(), 2, blob);
    EXPECT_EQ(static_cast<unsigned char>(blob[0]), kChannelsFloat32);
    EXPECT_EQ(decode_channels(blob.data(), blob.size()), row);
}

TEST(EncodeChannels, RandomRowsRoundTripBitForBit) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> angle(-200.0, 200.0);
    std::uniform_int_distribution<int> precision(0, 12), chance(0, 9);
    char text[64];
    std::string blob;
    int tags[9] = {};
    for (int i = 0; i < 6000; ++i) {
        const int p = precision(rng);
        const bool fixed = i % 2 == 0;  // "%.6f" as CMU writes, or "%g" as Bandai does
        std::vector<double> row(40);
        for (double& v : row) {
            const double x = chance(rng) == 0 ? -0.0 : chance(rng) == 1 ? angle(rng) * 1e-9 : angle(rng);
            std::snprintf(text, sizeof text, fixed ? "%.*f" : "%.*g", p, x);
            v = parse(text);
        }
        encode_channels(row.data(), static_cast<int>(row.size()), blob);
        ++tags[static_cast<unsigned char>(blob[0]) % 9];
        const auto back = decode_channels(blob.data(), blob.size());
        ASSERT_EQ(back.size(), row.size());
        ASSERT_EQ(std::memcmp(back.data(), row.data(), row.size() * sizeof(double)), 0)
            << (fixed ? "%." : "%g ") << p << " tag " << int(blob[0]);
    }
    EXPECT_GT(tags[kChannelsDecimal], 100);
    EXPECT_GT(tags[kChannelsFloat32], 100);
    EXPECT_GT(tags[kChannelsFloat64], 100);
}

TEST(EncodeChannels, EmptyRowIsJustTheTag) {
    std::string blob;
    encode_channels(nullptr, 0, blob);
    ASSERT_EQ(blob.size(), 1u);
    EXPECT_TRUE(decode_channels(blob.data(), blob.size()).empty());
}

TEST(DecodeChannels, RejectsWhatIsNotAChannelBlob) {
    const unsigned char bad_tag[5] = {5, 0, 0, 0, 0};
    const unsigned char short_row[4] = {4, 0, 0, 0};
    const unsigned char truncated_varint[4] = {1, 6, 0x05, 0x80};
    const unsigned char too_many_decimals[3] = {1, 10, 0x05};
    const unsigned char no_decimals_byte[1] = {1};
    EXPECT_THROW(decode_channels(truncated_varint, sizeof truncated_varint), std::invalid_argument);
    EXPECT_THROW(decode_channels(too_many_decimals, sizeof too_many_decimals), std::invalid_argument);
    EXPECT_THROW(decode_channels(no_decimals_byte, sizeof no_decimals_byte), std::invalid_argument);
    const unsigned char two_values[4] = {1, 2, 0x05, 0x80 | 0x10};
    EXPECT_THROW(decode_channels(two_values, sizeof two_values), std::invalid_argument);
    const unsigned char fine[4] = {1, 2, 0x05, 0x10};  // -0.02, 0.08
    EXPECT_EQ(decode_channels(fine, sizeof fine), (std::vector<double>{-0.02, 0.08}));
    EXPECT_THROW(decode_channels(bad_tag, 0), std::invalid_argument);
    try {
        decode_channels(bad_tag, sizeof bad_tag);
        FAIL() << "no error";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("unknown tag 5"), std::string::npos) << e.what();
    }
    EXPECT_THROW(decode_channels(short_row, sizeof short_row), std::invalid_argument);
}

TEST(Vectors, RootFirstThenBonesAsLittleEndianFloats) {
    BoneFrame frame;
    frame.root_vector = glm::vec3(0.0f, 0.0f, 1.0f);
    for (int b = 0; b < kBoneCount; ++b) frame.bones[b] = glm::vec3(b + 0.5f, -b * 2.0f, 1e-3f * b);
    unsigned char blob[kVectorBlobSize];
    encode_vectors(frame, blob);
    EXPECT_EQ(read_float32_le(blob + 8), 1.0f);
    EXPECT_EQ(read_float32_le(blob + 4 * (3 + 3 * 7)), 7.5f);       // bone 7, x
    EXPECT_EQ(read_float32_le(blob + 4 * (3 + 3 * 7 + 1)), -14.0f);  // bone 7, y
    const unsigned char one[4] = {0x00, 0x00, 0x80, 0x3F};
    EXPECT_EQ(std::memcmp(blob + 8, one, 4), 0);
    const BoneFrame back = decode_vectors(blob, sizeof blob);
    EXPECT_EQ(back.root_vector, frame.root_vector);
    for (int b = 0; b < kBoneCount; ++b) EXPECT_EQ(back.bones[b], frame.bones[b]);
    EXPECT_THROW(decode_vectors(blob, sizeof blob - 4), std::invalid_argument);
}

TEST(DirectionCells, LittleEndianPairsThatReadBack) {
    const std::vector<std::uint16_t> cells{0, 1, 0x1234, 65535};
    std::vector<unsigned char> blob;
    encode_direction_cells(cells, blob);
    EXPECT_EQ(blob, (std::vector<unsigned char>{0, 0, 1, 0, 0x34, 0x12, 0xFF, 0xFF}));
    std::vector<std::uint16_t> back{7};
    decode_direction_cells(blob.data(), blob.size(), back);
    EXPECT_EQ(back, cells);
    EXPECT_THROW(decode_direction_cells(blob.data(), 3, back), std::invalid_argument);
    // Encoding replaces what out held; appending keeps it.
    encode_direction_cells({0x0102}, blob);
    EXPECT_EQ(blob, (std::vector<unsigned char>{2, 1}));
    append_direction_cells(cells, blob);
    EXPECT_EQ(blob, (std::vector<unsigned char>{2, 1, 0, 0, 1, 0, 0x34, 0x12, 0xFF, 0xFF}));
}

}  // namespace
}  // namespace posesketch
