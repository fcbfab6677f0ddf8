#include "bvh/bvh_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <sys/resource.h>

#include "trickle_source.h"

namespace posesketch {
namespace {

struct Parsed {
    Skeleton skeleton;
    MotionHeader motion;
    std::vector<std::vector<double>> frames;
    std::vector<long> lines;
    std::vector<ClipWarning> warnings;
};

Parsed parse(const std::string& text, const std::string& path = "clip.bvh", const BvhLimits& limits = {}) {
    MemorySource source(text);
    BvhReader reader(source, path, limits);
    Parsed out;
    out.skeleton = reader.read_header();
    out.motion = reader.motion();
    std::vector<double> row(std::size_t(out.skeleton.channel_count));
    while (reader.next_frame(row.data())) {
        out.frames.push_back(row);
        out.lines.push_back(reader.line());
    }
    out.warnings = reader.warnings();
    return out;
}

// The full what() of the error parsing `text` raises, or "no error".
std::string error_of(const std::string& text, const BvhLimits& limits = {}) {
    try {
        parse(text, "bad.bvh", limits);
    } catch (const BvhError& e) {
        return e.what();
    }
    return "no error";
}

// Two joints and an End Site; 9 channels. Lines are numbered in comments.
const char* const kSmallHierarchy =
    "HIERARCHY\n"                                                    // 1
    "ROOT Hips\n"                                                    // 2
    "{\n"                                                            // 3
    "\tOFFSET 0 0 0\n"                                               // 4
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"  // 5
    "\tJOINT Spine\n"                                                // 6
    "\t{\n"                                                          // 7
    "\t\tOFFSET 0 5.5 0\n"                                           // 8
    "\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"                 // 9
    "\t\tEnd Site\n"                                                 // 10
    "\t\t{\n"                                                        // 11
    "\t\t\tOFFSET 0 3 0\n"                                           // 12
    "\t\t}\n"                                                        // 13
    "\t}\n"                                                          // 14
    "}\n"                                                            // 15
    "MOTION\n";                                                      // 16

std::string small_clip(const std::string& frames_line, const std::string& rows) {
    return std::string(kSmallHierarchy) + frames_line + "Frame Time: 0.0333333\n" + rows;
}

const char* const kRow = "1 2 3 4 5 6 7 8 9\n";

// kSmallHierarchy with the first `from` replaced by `to`. A `from` that is not
// there is a mistake in the test, so it throws rather than test the original.
std::string small_hierarchy_with(std::string_view from, std::string_view to) {
    std::string text = kSmallHierarchy;
    const std::size_t at = text.find(from);
    if (at == std::string::npos) throw std::logic_error("not in kSmallHierarchy: " + std::string(from));
    return text.replace(at, from.size(), to);
}

TEST(BvhReader, ReadsSmallClip) {
    Parsed p = parse(small_clip("Frames: 2\n", "1 2 3 4 5 6 7 8 9\n-1 -2 -3 -4 -5 -6 -7 -8 -9.5\n"));
    ASSERT_EQ(p.skeleton.joints.size(), 3u);
    EXPECT_EQ(p.skeleton.channel_count, 9);
    const Joint& hips = p.skeleton.joints[0];
    EXPECT_EQ(hips.name, "Hips");
    EXPECT_EQ(hips.parent, -1);
    EXPECT_EQ(hips.first_channel, 0);
    ASSERT_EQ(hips.channels.size(), 6u);
    EXPECT_EQ(hips.channels[3], Channel::Zrotation);
    const Joint& spine = p.skeleton.joints[1];
    EXPECT_EQ(spine.parent, 0);
    EXPECT_EQ(spine.first_channel, 6);
    EXPECT_EQ(spine.offset, glm::dvec3(0, 5.5, 0));
    const Joint& end = p.skeleton.joints[2];
    EXPECT_TRUE(end.end_site);
    EXPECT_EQ(end.name, "");
    EXPECT_EQ(end.parent, 1);
    EXPECT_TRUE(end.channels.empty());
    EXPECT_EQ(end.offset, glm::dvec3(0, 3, 0));
    EXPECT_EQ(p.motion.frame_count, 2);
    EXPECT_DOUBLE_EQ(p.motion.frame_time, 0.0333333);
    ASSERT_EQ(p.frames.size(), 2u);
    EXPECT_EQ(p.frames[1][8], -9.5);
    EXPECT_EQ(p.lines, (std::vector<long>{19, 20}));
}


TEST(BvhReader, LineBeforeTheFirstRowIsZero) {
    std::string text = small_clip("Frames: 1\n", kRow);
    MemorySource source(text);
    BvhReader reader(source, "clip.bvh");
    reader.read_header();
    EXPECT_EQ(reader.line(), 0);
}

// ---- the grammar as real files write it -------------------------------------

TEST(BvhReader, SixChannelsOnEveryJoint) {
    // The Bandai Namco layout: positions and rotations on every joint.
    std::string text =
        "HIERARCHY\nROOT joint_Root\n{\n\tOFFSET 0 0 0\n"
        "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
        "\tJOINT Hips\n\t{\n\t\tOFFSET 0 90.5 0\n"
        "\t\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
        "\t\tJOINT Spine\n\t\t{\n\t\t\tOFFSET 0 10 0\n"
        "\t\t\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
        "\t\t\tEnd Site\n\t\t\t{\n\t\t\t\tOFFSET 0 0 0\n\t\t\t}\n\t\t}\n\t}\n}\n"
        "MOTION\nFrames: 1\nFrame Time: 0.0333333\n";
    for (int i = 0; i < 18; ++i) text += std::to_string(i) + (i < 17 ? " " : "\n");
    Parsed p = parse(text);
    EXPECT_EQ(p.skeleton.channel_count, 18);
    for (int j = 0; j < 3; ++j) {
        EXPECT_EQ(p.skeleton.joints[std::size_t(j)].channels.size(), 6u);
        EXPECT_EQ(p.skeleton.joints[std::size_t(j)].first_channel, 6 * j);
        EXPECT_EQ(p.skeleton.channel_list(j), "Xposition Yposition Zposition Zrotation Xrotation Yrotation");
    }
    EXPECT_EQ(p.frames[0][17], 17.0);
}

TEST(BvhReader, RotationOrderPerJointAndAnyChannelOrder) {
    std::string text =
        "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n"
        "  CHANNELS 6 Zrotation Yrotation Xrotation Xposition Yposition Zposition\n"
        "  JOINT A\n  {\n    OFFSET 1 0 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
        "    JOINT B\n    {\n      OFFSET 1 0 0\n      CHANNELS 2 Yrotation Xposition\n"
        "      End Site\n      {\n        OFFSET 1 0 0\n      }\n    }\n  }\n}\n"
        "MOTION\nFrames: 1\nFrame Time: 0.01\n1 2 3 4 5 6 7 8 9 10 11\n";
    Parsed p = parse(text);
    const auto& j = p.skeleton.joints;
    EXPECT_EQ(j[0].channels, (std::vector<Channel>{Channel::Zrotation, Channel::Yrotation, Channel::Xrotation,
                                                   Channel::Xposition, Channel::Yposition, Channel::Zposition}));
    EXPECT_EQ(p.skeleton.channel_list(1), "Zrotation Xrotation Yrotation");
    EXPECT_EQ(p.skeleton.channel_list(2), "Yrotation Xposition");
    EXPECT_EQ(j[2].first_channel, 9);
    EXPECT_EQ(p.skeleton.channel_count, 11);
}

TEST(BvhReader, CrlfLineEndingsGiveTheSameResultAndLines) {
    std::string lf = small_clip("Frames: 2\n", "1 2 3 4 5 6 7 8 9 \n9 8 7 6 5 4 3 2 1\n");
    std::string crlf;
    for (char c : lf) {
        if (c == '\n') crlf += '\r';
        crlf += c;
    }
    Parsed a = parse(lf), b = parse(crlf);
    EXPECT_EQ(a.frames, b.frames);
    EXPECT_EQ(a.lines, b.lines);
    EXPECT_EQ(b.skeleton.joints[1].name, "Spine");
    EXPECT_EQ(b.skeleton.signature(), a.skeleton.signature());
}

TEST(BvhReader, TabsAndSpacesAnywhere) {
    std::string text =
        "HIERARCHY\n  ROOT\tHips  \n {\n OFFSET\t0\t0  0\t\n CHANNELS\t3\tXrotation  Yrotation\tZrotation\n"
        " End Site\n {\n  OFFSET 0\t1 0\n }\n}\nMOTION\nFrames:\t1\nFrame Time:\t0.5\n\t1\t2  3 \t\n";
    Parsed p = parse(text);
    EXPECT_EQ(p.skeleton.joints[0].name, "Hips");
    EXPECT_EQ(p.frames[0], (std::vector<double>{1, 2, 3}));
    EXPECT_EQ(p.motion.frame_time, 0.5);
}

TEST(BvhReader, ScientificNotationAndSigns) {
    Parsed p = parse(small_clip("Frames: 1\n", "-2.47945e-15 1.87007e-05 1E+3 +4 -.5 6. 0.0 -0 5e-324\n"));
    const auto& r = p.frames[0];
    EXPECT_EQ(r[0], -2.47945e-15);
    EXPECT_EQ(r[1], 1.87007e-05);
    EXPECT_EQ(r[2], 1000.0);
    EXPECT_EQ(r[3], 4.0);
    EXPECT_EQ(r[4], -0.5);
    EXPECT_EQ(r[5], 6.0);
    EXPECT_EQ(r[6], 0.0);
    EXPECT_TRUE(std::signbit(r[7]));
    EXPECT_EQ(r[8], 5e-324);
}

TEST(BvhReader, ColonsAndSpacesInJointNames) {
    std::string text =
        "HIERARCHY\nROOT mixamorig:Hips {\n\tOFFSET 0 0 0\n\tCHANNELS 3 Xposition Yposition Zposition\n"
        "\tJOINT mixamorig:Left Up Leg{\n\t\tOFFSET 1 0 0\n\t\tCHANNELS 1 Xrotation\n"
        "\t\tEnd Site {\n\t\t\tOFFSET 0 0 1\n\t\t}\n\t}\n}\nMOTION\nFrames: 1\nFrame Time: 0.04\n1 2 3 4\n";
    Parsed p = parse(text);
    EXPECT_EQ(p.skeleton.joints[0].name, "mixamorig:Hips");
    EXPECT_EQ(p.skeleton.joints[1].name, "mixamorig:Left Up Leg");
    EXPECT_EQ(p.skeleton.find("mixamorig:Left Up Leg"), 1);
    EXPECT_TRUE(p.skeleton.joints[2].end_site);
}

TEST(BvhReader, JointsWithoutChannels) {
    // "CHANNELS 0" and a joint with no CHANNELS line at all both have none.
    std::string text =
        "HIERARCHY\nROOT Root\n{\n\tOFFSET 0 0 0\n\tCHANNELS 0\n"
        "\tJOINT Hips\n\t{\n\t\tOFFSET 0 1 0\n\t\tCHANNELS 3 Xposition Yposition Zposition\n"
        "\t\tJOINT Fixed\n\t\t{\n\t\t\tOFFSET 0 1 0\n"
        "\t\t\tJOINT Arm\n\t\t\t{\n\t\t\t\tOFFSET 1 0 0\n\t\t\t\tCHANNELS 1 Zrotation\n"
        "\t\t\t\tEnd Site\n\t\t\t\t{\n\t\t\t\t\tOFFSET 1 0 0\n\t\t\t\t}\n\t\t\t}\n\t\t}\n\t}\n}\n"
        "MOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3 4\n";
    Parsed p = parse(text);
    const auto& j = p.skeleton.joints;
    ASSERT_EQ(j.size(), 5u);
    EXPECT_TRUE(j[0].channels.empty());
    EXPECT_EQ(j[1].first_channel, 0);
    EXPECT_TRUE(j[2].channels.empty());
    EXPECT_EQ(p.skeleton.channel_list(2), "");
    EXPECT_EQ(j[3].first_channel, 3);
    EXPECT_EQ(j[3].parent, 2);
    EXPECT_EQ(p.frames[0][3], 4.0);
}

TEST(BvhReader, FramesZeroIsARestPose) {
    std::string text = small_clip("Frames: 0\n", "\n  \n");
    MemorySource source(text);
    BvhReader reader(source, "clip.bvh");
    reader.read_header();
    EXPECT_EQ(reader.motion().frame_count, 0);
    std::vector<double> row(9);
    EXPECT_FALSE(reader.next_frame(row.data()));
    EXPECT_FALSE(reader.next_frame(row.data()));
}

TEST(BvhReader, KeywordsInAnyCase) {
    std::string text =
        "hierarchy\nroot Hips\n{\noffset 0 0 0\nchannels 3 XPOSITION yposition Zposition\n"
        "end site\n{\nOffset 0 1 0\n}\n}\nmotion\nFRAMES: 1\nframe time: 0.1\n1 2 3\n";
    Parsed p = parse(text);
    EXPECT_EQ(p.skeleton.channel_list(0), "Xposition Yposition Zposition");
    EXPECT_EQ(p.frames.size(), 1u);
}

TEST(BvhReader, BlankLinesBetweenRowsAndNoFinalNewline) {
    Parsed p = parse(small_clip("Frames: 3\n", "\n1 2 3 4 5 6 7 8 9\n   \n\t\r\n2 2 3 4 5 6 7 8 9\n3 2 3 4 5 6 7 8 9"));
    ASSERT_EQ(p.frames.size(), 3u);
    EXPECT_EQ(p.frames[2][0], 3.0);
    EXPECT_EQ(p.lines, (std::vector<long>{20, 23, 24}));
}

TEST(BvhReader, WhiteSpaceAfterTheLastFrameIsFine) {
    Parsed p = parse(small_clip("Frames: 1\n", std::string(kRow) + "\n\n   \t\n\r\n"));
    EXPECT_EQ(p.frames.size(), 1u);
}

TEST(BvhReader, ByteOrderMarkAndFramesWithoutSpace) {
    std::string text = "\xEF\xBB\xBF" + small_clip("Frames:2\n", std::string(kRow) + kRow);
    EXPECT_EQ(parse(text).frames.size(), 2u);
}

std::string many_rows_clip(int rows) {
    std::string text = small_clip("Frames: " + std::to_string(rows) + "\n", "");
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < 9; ++c) {
            text += std::to_string(r * 0.001 - c * 1.25e-7 + c);
            text += c < 8 ? (c % 3 ? " " : "\t") : (r % 2 ? "\r\n" : "\n");
        }
    }
    return text;
}

TEST(BvhReader, ShortReadsGiveTheSameResult) {
    // Over 256 KiB, so rows also straddle the reader's own buffer boundary.
    std::string text = many_rows_clip(4000);
    ASSERT_GT(text.size(), 300000u);
    Parsed whole = parse(text);
    ASSERT_EQ(whole.frames.size(), 4000u);
    for (std::size_t step : {1u, 3u, 7u, 4096u}) {
        testing::TrickleSource source(text, step);
        BvhReader reader(source, "clip.bvh");
        const Skeleton& skeleton = reader.read_header();
        EXPECT_EQ(skeleton.signature(), whole.skeleton.signature());
        std::vector<double> row(9);
        std::size_t n = 0;
        while (reader.next_frame(row.data())) {
            ASSERT_LT(n, whole.frames.size());
            ASSERT_EQ(row, whole.frames[n]) << "row " << n << " step " << step;
            ASSERT_EQ(reader.line(), whole.lines[n]);
            ++n;
        }
        EXPECT_EQ(n, 4000u);
    }
}

TEST(BvhReader, ValuesMatchAnIndependentParse) {
    // Each row value is compared with strtod of the same token (in the C
    // locale, which the test does not change).
    std::string text = many_rows_clip(50);
    Parsed p = parse(text);
    std::size_t start = text.find("Frame Time:");
    start = text.find('\n', start) + 1;
    const char* cursor = text.c_str() + start;
    for (const auto& row : p.frames)
        for (double v : row) {
            char* next = nullptr;
            double expected = std::strtod(cursor, &next);
            ASSERT_EQ(v, expected);
            cursor = next;
        }
}

TEST(BvhReader, EveryNumberFormIsReadToTheNearestDouble) {
    // Tokens in the forms exporters write and at the edges of the reader's
    // fast decimal path (19 digits, 2^53, powers of ten past 22), each
    // compared bit for bit with strtod of the same token in the C locale.
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::uniform_int_distribution<int> exponent(-40, 40), precision(1, 19), form(0, 5);
    std::vector<std::string> tokens = {
        "9007199254740992", "9007199254740993", "9007199254740994", "-9007199254740993.0",
        "1234567890123456789", "12345678901234567890", "0.1234567890123456789", "1e22", "1e23",
        "123456e-22", "123456e-23", "4.9406564584124654e-324", "2.2250738585072011e-308",
        "1.7976931348623157e308", "0000000000000000000000000.5", "1.e5", "+.5", "-0.0", "00",
        "0.30000000000000004", "1E-05", "7e+0", "3.14159265358979323846264338327950288"};
    char buf[64];
    for (int i = 0; i < 20000; ++i) {
        double v = unit(rng) * std::pow(10.0, exponent(rng));
        int p = precision(rng);
        switch (form(rng)) {
            case 0: std::snprintf(buf, sizeof buf, "%.*g", p, v); break;
            case 1: std::snprintf(buf, sizeof buf, "%.*e", p, v); break;
            case 2: std::snprintf(buf, sizeof buf, "%.*f", p % 10, v / 1e30); break;
            case 3: std::snprintf(buf, sizeof buf, "%.6f", v); break;
            case 4: std::snprintf(buf, sizeof buf, "%.17g", v); break;
            default: std::snprintf(buf, sizeof buf, "%lldE%d", (long long)(rng() >> (rng() % 64)), exponent(rng) - 5);
        }
        tokens.push_back(buf);
    }
    while (tokens.size() % 9) tokens.push_back("1");
    std::string rows;
    for (std::size_t i = 0; i < tokens.size(); ++i) rows += tokens[i] + (i % 9 == 8 ? "\n" : " ");
    Parsed parsed = parse(small_clip("Frames: " + std::to_string(tokens.size() / 9) + "\n", rows));
    ASSERT_EQ(parsed.frames.size() * 9, tokens.size());
    for (std::size_t i = 0; i < tokens.size(); ++i) {
        double expected = std::strtod(tokens[i].c_str(), nullptr);
        double got = parsed.frames[i / 9][i % 9];
        ASSERT_EQ(std::memcmp(&got, &expected, sizeof got), 0)
            << tokens[i] << ": " << std::hexfloat << got << " vs " << expected;
    }
}

// ---- accepted with a warning ----------------------------------------------

TEST(BvhReaderWarnings, OneRowMoreThanAnnouncedIsIgnored) {
    // assimp's own test model has one row more than its Frames: count.
    const Parsed p = parse(small_clip("Frames: 2\n", std::string(kRow) + kRow + "\n9 8 7 6 5 4 3 2 1\n\n"));
    ASSERT_EQ(p.frames.size(), 2u);
    EXPECT_EQ(p.frames[1][0], 1.0);
    EXPECT_EQ(p.lines, (std::vector<long>{19, 20}));
    ASSERT_EQ(p.warnings.size(), 1u);
    EXPECT_EQ(p.warnings[0].kind, WarningKind::extra_frame_row);
    EXPECT_EQ(p.warnings[0].line, 22);
    EXPECT_EQ(warning_text("clip.bvh", p.warnings[0]),
              "clip.bvh:22: warning: one frame row more than the 2 announced by 'Frames:': the 2 announced "
              "frames are imported, this row is ignored");

    // Frames: 0 and one row: a rest pose, and the row ignored.
    const Parsed rest = parse(small_clip("Frames: 0\n", kRow));
    EXPECT_TRUE(rest.frames.empty());
    ASSERT_EQ(rest.warnings.size(), 1u);
    EXPECT_EQ(rest.warnings[0].line, 19);

    // No warning when the rows match.
    EXPECT_TRUE(parse(small_clip("Frames: 2\n", std::string(kRow) + kRow + "  \n")).warnings.empty());
}

TEST(BvhReaderWarnings, ExtraRowReadAcrossEveryShortRead) {
    const std::string text = small_clip("Frames: 2\n", std::string(kRow) + "-1.5 2 3 4 5 6 7 8 9\n" + kRow);
    for (std::size_t step : {1u, 2u, 3u, 7u, 64u}) {
        testing::TrickleSource source(text, step);
        BvhReader reader(source, "clip.bvh");
        const Skeleton& skeleton = reader.read_header();
        std::vector<double> row(std::size_t(skeleton.channel_count));
        int frames = 0;
        while (reader.next_frame(row.data())) ++frames;
        EXPECT_EQ(frames, 2) << step;
        EXPECT_EQ(row[0], -1.5) << step;  // the ignored row is not handed out
        ASSERT_EQ(reader.warnings().size(), 1u) << step;
        EXPECT_EQ(reader.warnings()[0].line, 21) << step;
    }
}

TEST(BvhReaderWarnings, NamedEndSiteIsAnEndSite) {
    for (const std::string& written :
         {std::string("\t\tEnd Site Head_end\n"), std::string("\t\tEnd Site4\n"), std::string("\t\tEND SITE Tip of head\n")}) {
        const Parsed p = parse(small_hierarchy_with("\t\tEnd Site\n", written) + "Frames: 1\nFrame Time: 0.04\n" + kRow);
        ASSERT_EQ(p.skeleton.joints.size(), 3u) << written;
        EXPECT_TRUE(p.skeleton.joints[2].end_site);
        EXPECT_EQ(p.skeleton.joints[2].name, "");
        EXPECT_EQ(p.skeleton.joints[2].offset, glm::dvec3(0, 3, 0));
        ASSERT_EQ(p.warnings.size(), 1u) << written;
        EXPECT_EQ(p.warnings[0].kind, WarningKind::named_end_site);
        EXPECT_EQ(p.warnings[0].line, 10);
    }
    const Parsed named = parse(small_hierarchy_with("\t\tEnd Site\n\t\t{\n", "\t\tEnd Site Head_end {\n") +
                               "Frames: 1\nFrame Time: 0.04\n" + kRow);
    ASSERT_EQ(named.warnings.size(), 1u);
    EXPECT_EQ(warning_text("clip.bvh", named.warnings[0]),
              "clip.bvh:10: warning: End Site followed by a name, 'Head_end': End Sites have no name in BVH, so it "
              "is ignored");
    EXPECT_EQ(named.skeleton.joints.size(), 3u);
    // Plain End Sites, with the brace on their line or not, warn about nothing.
    EXPECT_TRUE(parse(small_clip("Frames: 1\n", kRow)).warnings.empty());
    EXPECT_TRUE(parse(small_hierarchy_with("\t\tEnd Site\n\t\t{\n", "\t\tEnd Site{\n") +
                      "Frames: 1\nFrame Time: 0.04\n" + kRow)
                    .warnings.empty());
    // "End" alone is still an error.
    EXPECT_EQ(error_of(small_hierarchy_with("\t\tEnd Site\n", "\t\tEnd\n") + "Frames: 1\nFrame Time: 0.04\n" + kRow),
              "bad.bvh:10: expected 'End Site', found 'End' without 'Site'");
}

// ---- limits on the hierarchy ------------------------------------------------

// ROOT with a chain of `depth` joints below it, each with an End Site.
std::string chain_clip(int depth) {
    std::string text = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n";
    for (int i = 1; i <= depth; ++i) text += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 1 0\n";
    text += "End Site\n{\nOFFSET 0 1 0\n}\n";
    for (int i = 0; i <= depth; ++i) text += "}\n";
    return text + "MOTION\nFrames: 1\nFrame Time: 0.04\n1 2 3\n";
}

TEST(BvhReaderLimits, JointsAndDepthUpToTheLimitsAreRead) {
    // 6 joints and the End Site, 6 levels deep at the End Site.
    const Parsed p = parse(chain_clip(5), "clip.bvh", BvhLimits{7, 6});
    EXPECT_EQ(p.skeleton.joints.size(), 7u);
    EXPECT_EQ(p.frames.size(), 1u);
    // The defaults take rigs far larger than any real one.
    EXPECT_EQ(parse(chain_clip(900)).skeleton.joints.size(), 902u);
}

TEST(BvhReaderLimits, BeyondTheLimitsIsAnErrorAtTheJointsLine) {
    // Line 3 * i + 3 opens joint j{i}; the End Site below j5 is on line 21.
    EXPECT_EQ(error_of(chain_clip(5), BvhLimits{6, 100}),
              "bad.bvh:21: too many joints: End Site of 'j5' is joint 7, over the limit of 6 (End Sites count; raise "
              "it with the max_joints option, --max-joints)");
    EXPECT_EQ(error_of(chain_clip(5), BvhLimits{100, 4}),
              "bad.bvh:18: hierarchy too deep: joint 'j5' is 5 levels below ROOT, over the limit of 4 (raise it with "
              "the max_depth option, --max-depth)");
    const std::string deep = error_of(chain_clip(1001));
    EXPECT_EQ(deep, "bad.bvh:3006: hierarchy too deep: joint 'j1001' is 1001 levels below ROOT, over the limit of "
                    "1000 (raise it with the max_depth option, --max-depth)");
}

// ---- one test per kind of bad input, with the full message ----------------

TEST(BvhReaderErrors, EmptyFile) { EXPECT_EQ(error_of(""), "bad.bvh:1: empty file, expected HIERARCHY"); }

TEST(BvhReaderErrors, OnlyWhiteSpace) {
    EXPECT_EQ(error_of("\n  \n\n"), "bad.bvh:3: expected HIERARCHY, found only white space");
}

TEST(BvhReaderErrors, DoesNotStartWithHierarchy) {
    EXPECT_EQ(error_of("\nROOT Hips\n{\n"), "bad.bvh:2: not a BVH file: it does not start with HIERARCHY");
    // Nothing of the file is shown: it may be any file the process can read.
    EXPECT_EQ(error_of("root:$6$secret:19000:0:99999:7:::\n"), "bad.bvh:1: not a BVH file: it does not start with HIERARCHY");
}

TEST(BvhReaderErrors, LineBreaksThatAreBareCarriageReturns) {
    std::string text = small_clip("Frames: 1\n", kRow);
    for (char& c : text)
        if (c == '\n') c = '\r';
    EXPECT_EQ(error_of(text),
              "bad.bvh:1: the line breaks are bare carriage returns (CR, as classic Mac OS wrote them): convert them to "
              "LF or CRLF");
    // A first line longer than the buffer says the same, not that the line is too long.
    std::string big = "HIERARCHY\rROOT Hips\r{\r";
    while (big.size() < 300000) big += "\tJOINT J" + std::to_string(big.size()) + "\r\t{\r\t\tOFFSET 0 1 0\r\t}\r";
    EXPECT_EQ(error_of(big).substr(0, 60), "bad.bvh:1: the line breaks are bare carriage returns (CR, as");
    // CRLF still reads (CrlfLineEndingsGiveTheSameResultAndLines).
}

TEST(BvhReaderErrors, NoRoot) {
    EXPECT_EQ(error_of("HIERARCHY\nJOINT Hips\n"), "bad.bvh:2: expected ROOT after HIERARCHY, found 'JOINT'");
    EXPECT_EQ(error_of("HIERARCHY\n"), "bad.bvh:1: unexpected end of file, expected ROOT");
}

TEST(BvhReaderErrors, TruncatedHierarchy) {
    std::string text = kSmallHierarchy;
    text = text.substr(0, text.find("\t\tEnd Site"));  // ends after line 9
    EXPECT_EQ(error_of(text), "bad.bvh:9: unexpected end of file inside the hierarchy: joint 'Spine' is not closed");
    // Cut inside a line (no final line break) and inside an End Site.
    text = kSmallHierarchy;
    text = text.substr(0, text.find("\t\t\tOFFSET 0 3 0") + 15);
    EXPECT_EQ(error_of(text),
              "bad.bvh:12: unexpected end of file inside the hierarchy: End Site of 'Spine' is not closed");
}

TEST(BvhReaderErrors, NoMotion) {
    std::string text = kSmallHierarchy;
    text = text.substr(0, text.find("MOTION"));
    EXPECT_EQ(error_of(text), "bad.bvh:15: unexpected end of file, expected MOTION");
    EXPECT_EQ(error_of(text + "Frames: 1\n"), "bad.bvh:16: expected MOTION after the hierarchy, found 'Frames:'");
}

TEST(BvhReaderErrors, TruncatedMotion) {
    EXPECT_EQ(error_of(small_clip("Frames: 3\n", std::string(kRow) + kRow)),
              "bad.bvh:20: unexpected end of file: 'Frames:' announced 3 frames, found 2");
}

TEST(BvhReaderErrors, RowWithTooFewValues) {
    EXPECT_EQ(error_of(small_clip("Frames: 2\n", std::string(kRow) + "1 2 3 4 5 6 7 8\n")),
              "bad.bvh:20: frame row has 8 values, expected 9");
}

TEST(BvhReaderErrors, RowWithTooManyValues) {
    EXPECT_EQ(error_of(small_clip("Frames: 2\n", "1 2 3 4 5 6 7 8 9 10\n" + std::string(kRow))),
              "bad.bvh:19: frame row has more values than the 9 expected");
}

// A row of 64 MB is refused at its tenth value, not read to its end.
TEST(BvhReaderErrors, HugeRowStopsAtTheExpectedCount) {
    class EndlessRow final : public ByteSource {
    public:
        explicit EndlessRow(std::string header) : header_(std::move(header)) {}
        std::size_t read(char* buf, std::size_t n) override {
            // The header, then 64 MB of "1 1 1 ..." and the row's line break.
            const std::uint64_t total = header_.size() + (std::uint64_t(64) << 20) + 1;
            std::size_t given = 0;
            for (; given < n && at_ < total; ++given, ++at_)
                buf[given] = at_ < header_.size() ? header_[at_]
                             : at_ + 1 == total   ? '\n'
                             : (at_ - header_.size()) % 2 ? ' ' : '1';
            return given;
        }
        std::uint64_t at_ = 0;

    private:
        std::string header_;
    };
    EndlessRow source(small_clip("Frames: 1\n", ""));
    BvhReader reader(source, "endless.bvh");
    reader.read_header();
    double row[9];
    try {
        reader.next_frame(row);
        FAIL() << "no error";
    } catch (const BvhError& e) {
        EXPECT_STREQ(e.what(), "endless.bvh:19: frame row has more values than the 9 expected");
    }
    EXPECT_LT(source.at_, 1u << 20);
}

TEST(BvhReaderErrors, FileCutInTheMiddleOfARow) {
    EXPECT_EQ(error_of(small_clip("Frames: 3\n", std::string(kRow) + "1 2 3 4 5")),
              "bad.bvh:20: unexpected end of file in the middle of frame row 2 of 3 (5 of its 9 values)");
    EXPECT_EQ(error_of(small_clip("Frames: 1\n", "1 2 3 4 5 6 7 8 ")),
              "bad.bvh:19: unexpected end of file in the middle of frame row 1 of 1 (8 of its 9 values)");
    // A short row with its line break is a short row, wherever it is.
    EXPECT_EQ(error_of(small_clip("Frames: 2\n", std::string(kRow) + "1 2 3 4 5\n")),
              "bad.bvh:20: frame row has 5 values, expected 9");
}

TEST(BvhReaderErrors, RowSplitOverTwoLines) {
    EXPECT_EQ(error_of(small_clip("Frames: 1\n", "1 2 3 4 5\n6 7 8 9\n")),
              "bad.bvh:19: frame row has 5 values, expected 9");
}

// One extra row is accepted with a warning (below); a second is not.
TEST(BvhReaderErrors, MoreRowsThanAnnounced) {
    EXPECT_EQ(error_of(small_clip("Frames: 1\n", std::string(kRow) + "\n" + kRow + kRow)),
              "bad.bvh:22: more frame rows than the 1 announced by 'Frames:' (one extra row is ignored with a "
              "warning; this is a second)");
    EXPECT_EQ(error_of(small_clip("Frames: 0\n", std::string(kRow) + kRow)),
              "bad.bvh:20: more frame rows than the 0 announced by 'Frames:' (one extra row is ignored with a "
              "warning; this is a second)");
    // The extra row is checked like any other.
    EXPECT_EQ(error_of(small_clip("Frames: 1\n", std::string(kRow) + "1 2 3\n")),
              "bad.bvh:20: frame row has 3 values, expected 9");
    EXPECT_EQ(error_of(small_clip("Frames: 1\n", std::string(kRow) + "1 2 x 4 5 6 7 8 9\n")),
              "bad.bvh:20: expected a number in frame row, found 'x'");
    EXPECT_EQ(error_of(small_clip("Frames: 1\n", std::string(kRow) + kRow + "EOF\n")),
              "bad.bvh:21: unexpected text after the last frame: 'EOF'");
}

TEST(BvhReaderErrors, TextAfterTheLastFrame) {
    EXPECT_EQ(error_of(small_clip("Frames: 1\n", std::string(kRow) + "  \nEOF marker\n")),
              "bad.bvh:21: unexpected text after the last frame: 'EOF'");
}

TEST(BvhReaderErrors, MissingFrames) {
    EXPECT_EQ(error_of(std::string(kSmallHierarchy) + "Frame Time: 0.03\n" + kRow),
              "bad.bvh:17: expected 'Frames:' after MOTION, found 'Frame Time: 0.03'");
    EXPECT_EQ(error_of(std::string(kSmallHierarchy) + "\n"),
              "bad.bvh:17: unexpected end of file, expected 'Frames:'");
}

TEST(BvhReaderErrors, MissingFrameTime) {
    EXPECT_EQ(error_of(std::string(kSmallHierarchy) + "Frames: 1\n" + kRow),
              "bad.bvh:18: expected 'Frame Time:' after 'Frames:', found '1 2 3 4 5 6 7 8 9'");
    EXPECT_EQ(error_of(std::string(kSmallHierarchy) + "Frames: 1\n"),
              "bad.bvh:17: unexpected end of file, expected 'Frame Time:'");
}

TEST(BvhReaderErrors, NonPositiveFrameTime) {
    std::string h = std::string(kSmallHierarchy) + "Frames: 1\n";
    EXPECT_EQ(error_of(h + "Frame Time: 0\n" + kRow), "bad.bvh:18: 'Frame Time:' must be positive, found '0'");
    EXPECT_EQ(error_of(h + "Frame Time: -0.01\n" + kRow),
              "bad.bvh:18: 'Frame Time:' must be positive, found '-0.01'");
}

TEST(BvhReaderErrors, NegativeFrames) {
    EXPECT_EQ(error_of(small_clip("Frames: -2\n", "")), "bad.bvh:17: 'Frames:' must not be negative, found -2");
}

TEST(BvhReaderErrors, NotANumberInFrames) {
    EXPECT_EQ(error_of(small_clip("Frames: 2.5\n", "")),
              "bad.bvh:17: expected a whole number of frames after 'Frames:', found '2.5'");
    EXPECT_EQ(error_of(small_clip("Frames: nan\n", "")),
              "bad.bvh:17: expected a whole number of frames after 'Frames:', found 'nan'");
    EXPECT_EQ(error_of(small_clip("Frames:\n", "")),
              "bad.bvh:17: expected a whole number of frames after 'Frames:', found nothing");
}

// The number grammar is the same everywhere a number is read; each bad
// token is tried in every place.
class NotANumber : public ::testing::TestWithParam<const char*> {};

TEST_P(NotANumber, InOffset) {
    std::string token = GetParam();
    std::string text = small_hierarchy_with("OFFSET 0 5.5 0", "OFFSET 0 " + token + " 0");
    EXPECT_EQ(error_of(text + "Frames: 0\nFrame Time: 1\n"),
              "bad.bvh:8: expected a number in OFFSET, found '" + token + "'");
}

TEST_P(NotANumber, InFrameTime) {
    std::string token = GetParam();
    EXPECT_EQ(error_of(std::string(kSmallHierarchy) + "Frames: 0\nFrame Time: " + token + "\n"),
              "bad.bvh:18: expected a number after 'Frame Time:', found '" + token + "'");
}

TEST_P(NotANumber, InFrameRow) {
    std::string token = GetParam();
    EXPECT_EQ(error_of(small_clip("Frames: 2\n", std::string(kRow) + "1 2 3 " + token + " 5 6 7 8 9\n")),
              "bad.bvh:20: expected a number in frame row, found '" + token + "'");
}

TEST_P(NotANumber, InChannelsCount) {
    std::string token = GetParam();
    std::string text = small_hierarchy_with("CHANNELS 3", "CHANNELS " + token);
    EXPECT_EQ(error_of(text + "Frames: 0\nFrame Time: 1\n"),
              "bad.bvh:9: expected a channel count (a whole number 0 to 6) after CHANNELS, found '" + token + "'");
}

TEST_P(NotANumber, InFramesCount) {
    std::string token = GetParam();
    EXPECT_EQ(error_of(small_clip("Frames: " + token + "\n", "")),
              "bad.bvh:17: expected a whole number of frames after 'Frames:', found '" + token + "'");
}

INSTANTIATE_TEST_SUITE_P(BvhReaderErrors, NotANumber,
                         ::testing::Values("nan", "-nan", "inf", "-inf", "infinity", "-1.#IND", "1,5", "abc",
                                           "0x10", "1e", "--1", "+-1", ".", "-", "1..2", "NaN"));

TEST(BvhReaderErrors, NumberOutOfRange) {
    EXPECT_EQ(error_of(small_clip("Frames: 1\n", "1 2 3 4 1e400 6 7 8 9\n")),
              "bad.bvh:19: number out of range in frame row: '1e400'");
    std::string text = small_hierarchy_with("OFFSET 0 5.5 0", "OFFSET 0 -1e999 0");
    EXPECT_EQ(error_of(text + "Frames: 0\nFrame Time: 1\n"), "bad.bvh:8: number out of range in OFFSET: '-1e999'");
}

TEST(BvhReaderErrors, OffsetWithTooFewNumbers) {
    EXPECT_EQ(error_of(small_hierarchy_with("OFFSET 0 5.5 0", "OFFSET 0 5.5")),
              "bad.bvh:8: OFFSET needs 3 numbers on its line, found 2");
}

TEST(BvhReaderErrors, DuplicateJointNames) {
    EXPECT_EQ(error_of(small_hierarchy_with("JOINT Spine", "JOINT Hips")),
              "bad.bvh:6: duplicate joint name 'Hips' (first defined at line 2)");
}

TEST(BvhReaderErrors, UnknownChannelName) {
    EXPECT_EQ(error_of(small_hierarchy_with("Xrotation Yrotation\n\t\tEnd", "Wrotation Yrotation\n\t\tEnd")),
              "bad.bvh:9: unknown channel 'Wrotation', expected Xposition, Yposition, Zposition, "
                              "Xrotation, Yrotation or Zrotation");
}

TEST(BvhReaderErrors, ChannelCountOutOfRange) {
    EXPECT_EQ(error_of(small_hierarchy_with("CHANNELS 3", "CHANNELS 7")),
              "bad.bvh:9: CHANNELS count must be 0 to 6, found 7");
    EXPECT_EQ(error_of(small_hierarchy_with("CHANNELS 3", "CHANNELS -1")),
              "bad.bvh:9: CHANNELS count must be 0 to 6, found -1");
}

TEST(BvhReaderErrors, ChannelCountDisagreesWithNames) {
    EXPECT_EQ(error_of(small_hierarchy_with("CHANNELS 3", "CHANNELS 2")),
              "bad.bvh:9: CHANNELS 2 lists 3 channel names");
    EXPECT_EQ(error_of(small_hierarchy_with("CHANNELS 3", "CHANNELS 4")),
              "bad.bvh:9: CHANNELS 4 lists 3 channel names");
}

TEST(BvhReaderErrors, SameChannelTwice) {
    EXPECT_EQ(error_of(small_hierarchy_with("Zrotation Xrotation Yrotation\n\t\tEnd",
                                            "Zrotation Xrotation Zrotation\n\t\tEnd")),
              "bad.bvh:9: channel Zrotation listed twice in joint 'Spine'");
}

TEST(BvhReaderErrors, SecondRoot) {
    EXPECT_EQ(error_of(small_hierarchy_with("MOTION", "ROOT Other\n{\n\tOFFSET 0 0 0\n}\nMOTION")),
              "bad.bvh:16: a second ROOT: only one skeleton per file is supported");
}

TEST(BvhReaderErrors, RootInsideAJoint) {
    EXPECT_EQ(error_of(small_hierarchy_with("JOINT Spine", "ROOT Spine")),
              "bad.bvh:6: ROOT inside joint 'Hips': only one ROOT per file is supported");
}

TEST(BvhReaderErrors, JointWithoutAName) {
    EXPECT_EQ(error_of(small_hierarchy_with("JOINT Spine", "JOINT  ")), "bad.bvh:6: JOINT without a name");
    EXPECT_EQ(error_of(small_hierarchy_with("ROOT Hips\n{", "ROOT {")), "bad.bvh:2: ROOT without a name");
}

TEST(BvhReaderErrors, MissingOpeningBrace) {
    EXPECT_EQ(error_of(small_hierarchy_with("\t{\n\t\tOFFSET 0 5.5", "\t\tOFFSET 0 5.5")),
              "bad.bvh:7: expected '{' after joint 'Spine', found 'OFFSET'");
}

TEST(BvhReaderErrors, MissingClosingBrace) {
    EXPECT_EQ(error_of(small_hierarchy_with("}\nMOTION", "MOTION")),
              "bad.bvh:15: expected '}' to close joint 'Hips' before MOTION");
}

TEST(BvhReaderErrors, ExtraClosingBrace) {
    EXPECT_EQ(error_of(small_hierarchy_with("MOTION", "}\nMOTION")),
              "bad.bvh:16: unbalanced '}': the ROOT joint is already closed");
}

TEST(BvhReaderErrors, JointWithoutOffset) {
    EXPECT_EQ(error_of(small_hierarchy_with("\t\tOFFSET 0 5.5 0\n", "")),
              "bad.bvh:9: joint 'Spine' needs an OFFSET before its first child");
}

TEST(BvhReaderErrors, UnknownKeywordInAJoint) {
    EXPECT_EQ(error_of(small_hierarchy_with("\t\tOFFSET 0 5.5 0", "\t\tOFSET 0 5.5 0")),
              "bad.bvh:8: expected OFFSET, CHANNELS, JOINT, End Site or '}' in joint 'Spine', found 'OFSET'");
}

TEST(BvhReaderErrors, ChannelsInAnEndSite) {
    EXPECT_EQ(error_of(small_hierarchy_with("\t\t\tOFFSET 0 3 0", "\t\t\tCHANNELS 1 Xrotation\n\t\t\tOFFSET 0 3 0")),
              "bad.bvh:12: an End Site cannot have CHANNELS");
}

TEST(BvhReaderErrors, ChannelsButNoChannelsAndFrames) {
    std::string text = "HIERARCHY\nROOT A\n{\n\tOFFSET 0 0 0\n\tCHANNELS 0\n}\nMOTION\nFrames: 2\nFrame Time: 1\n";
    EXPECT_EQ(error_of(text), "bad.bvh:8: 'Frames: 2' but the hierarchy has no channels");
}

TEST(BvhReaderErrors, TokenLongerThanTheBuffer) {
    std::string huge = "1." + std::string(300000, '0');
    EXPECT_EQ(error_of(small_clip("Frames: 1\n", "1 2 3 4 5 " + huge + " 7 8 9\n")),
              "bad.bvh:19: a line or value longer than 262144 bytes");
}

TEST(BvhReaderErrors, NulByteInARow) {
    std::string row = "1 2 3 4 5 6 7 8 9\n";
    row[2] = '\0';
    EXPECT_EQ(error_of(small_clip("Frames: 1\n", row)), "bad.bvh:19: expected a number in frame row, found '\\x00'");
}

TEST(BvhReaderErrors, ErrorCarriesItsParts) {
    try {
        parse(small_clip("Frames: 1\n", "1 2\n"), "some/dir/clip.bvh");
        FAIL() << "no error";
    } catch (const BvhError& e) {
        EXPECT_EQ(e.path(), "some/dir/clip.bvh");
        EXPECT_EQ(e.line(), 19);
        EXPECT_EQ(e.reason(), "frame row has 2 values, expected 9");
        EXPECT_STREQ(e.what(), "some/dir/clip.bvh:19: frame row has 2 values, expected 9");
    }
}

TEST(BvhReaderErrors, CallsOutOfOrder) {
    std::string text = small_clip("Frames: 0\n", "");
    MemorySource source(text);
    BvhReader reader(source, "clip.bvh");
    double v[9];
    EXPECT_THROW(reader.next_frame(v), std::logic_error);
    reader.read_header();
    EXPECT_THROW(reader.read_header(), std::logic_error);
}

// ---- memory stays bounded on a huge motion ---------------------------------

// Produces a BVH clip of `rows` rows of 96 values (the CMU 31-joint layout)
// on demand, never holding more than one row of text.
class SyntheticClip final : public ByteSource {
public:
    explicit SyntheticClip(long rows) : rows_(rows) {
        text_ = "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n"
                "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n";
        for (int j = 1; j <= 30; ++j)
            text_ += "\tJOINT J" + std::to_string(j) + "\n\t{\n\t\tOFFSET 1 2 3\n"
                     "\t\tCHANNELS 3 Zrotation Yrotation Xrotation\n\t}\n";
        text_ += "}\nMOTION\nFrames: " + std::to_string(rows) + "\nFrame Time: 0.008333\n";
    }
    std::size_t read(char* buf, std::size_t n) override {
        std::size_t given = 0;
        while (given < n) {
            if (at_ == text_.size()) {
                if (next_row_ == rows_) break;
                make_row(next_row_++);
            }
            std::size_t take = std::min(n - given, text_.size() - at_);
            std::memcpy(buf + given, text_.data() + at_, take);
            given += take;
            at_ += take;
        }
        bytes_ += given;
        return given;
    }
    std::uint64_t bytes() const { return bytes_; }

private:
    // The first value is the row number, so the reader's rows can be checked.
    void make_row(long r) {
        text_ = std::to_string(r);
        for (int c = 1; c < 96; ++c) text_ += c % 2 ? " -12.345678" : " 1.5e-05";
        text_ += '\n';
        at_ = 0;
    }
    std::string text_;
    std::size_t at_ = 0;
    long rows_;
    long next_row_ = 0;
    std::uint64_t bytes_ = 0;
};

// Resident and peak resident memory in KiB, from /proc/self/status.
long status_kib(const char* field) {
    FILE* f = std::fopen("/proc/self/status", "r");
    if (!f) return -1;
    char line[256];
    long value = -1;
    std::size_t len = std::strlen(field);
    while (std::fgets(line, sizeof line, f))
        if (std::strncmp(line, field, len) == 0 && line[len] == ':') value = std::atol(line + len + 1);
    std::fclose(f);
    return value;
}

TEST(BvhReader, HugeMotionParsesInBoundedMemory) {
    if (status_kib("VmRSS") < 0) GTEST_SKIP() << "no /proc/self/status";
    // Reset the peak so that the check sees only this parse (Linux >= 4.0).
    if (FILE* f = std::fopen("/proc/self/clear_refs", "w")) {
        std::fputs("5", f);
        std::fclose(f);
    }
    const long rows = 600000;  // about 600 MB of text
    SyntheticClip source(rows);
    const long rss_before = status_kib("VmRSS");
    BvhReader reader(source, "synthetic.bvh");
    const Skeleton& skeleton = reader.read_header();
    ASSERT_EQ(skeleton.channel_count, 96);
    std::vector<double> row(96);
    long n = 0;
    while (reader.next_frame(row.data())) {
        if (row[0] != double(n) || row[1] != -12.345678 || row[2] != 1.5e-05) FAIL() << "row " << n;
        ++n;
    }
    EXPECT_EQ(n, rows);
    EXPECT_GT(source.bytes(), 500u * 1000 * 1000);
    const long peak = status_kib("VmHWM");
    // The reader's buffer is 256 KiB; a leak of even one value per row would
    // cost 4.8 MB here.
    EXPECT_LT(peak - rss_before, 4 * 1024) << "peak " << peak << " KiB, before " << rss_before << " KiB";
    EXPECT_LT(status_kib("VmRSS") - rss_before, 1024);
}

}  // namespace
}  // namespace posesketch
