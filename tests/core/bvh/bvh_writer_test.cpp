#include "bvh/bvh_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "bvh/bvh_reader.h"
#include "test_data.h"

namespace posesketch {
namespace {

struct Clip {
    Skeleton skeleton;
    MotionHeader motion;
    std::vector<double> values;  // rows one after another
};

Clip read_clip(ByteSource& source, const std::string& path) {
    BvhReader reader(source, path);
    Clip clip;
    clip.skeleton = reader.read_header();
    clip.motion = reader.motion();
    std::vector<double> row(std::size_t(clip.skeleton.channel_count));
    while (reader.next_frame(row.data())) clip.values.insert(clip.values.end(), row.begin(), row.end());
    return clip;
}

Clip read_text(const std::string& text) {
    MemorySource source(text);
    return read_clip(source, "written.bvh");
}

std::string write_text(const Clip& clip) {
    std::ostringstream out;
    write_bvh_header(out, clip.skeleton, clip.motion.frame_count, clip.motion.frame_time);
    int n = clip.skeleton.channel_count;
    for (long f = 0; f < clip.motion.frame_count; ++f)
        write_bvh_frame(out, clip.values.data() + f * n, n);
    return out.str();
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same_clip(const Clip& a, const Clip& b) {
    ASSERT_EQ(a.skeleton.joints.size(), b.skeleton.joints.size());
    EXPECT_EQ(a.skeleton.channel_count, b.skeleton.channel_count);
    for (std::size_t i = 0; i < a.skeleton.joints.size(); ++i) {
        const Joint& x = a.skeleton.joints[i];
        const Joint& y = b.skeleton.joints[i];
        EXPECT_EQ(x.name, y.name) << i;
        EXPECT_EQ(x.parent, y.parent) << i;
        EXPECT_EQ(x.end_site, y.end_site) << i;
        EXPECT_EQ(x.channels, y.channels) << i;
        EXPECT_EQ(x.first_channel, y.first_channel) << i;
        for (int k = 0; k < 3; ++k) EXPECT_TRUE(same_bits(x.offset[k], y.offset[k])) << i;
    }
    EXPECT_EQ(a.motion.frame_count, b.motion.frame_count);
    EXPECT_TRUE(same_bits(a.motion.frame_time, b.motion.frame_time));
    ASSERT_EQ(a.values.size(), b.values.size());
    for (std::size_t i = 0; i < a.values.size(); ++i)
        if (!same_bits(a.values[i], b.values[i])) {
            ADD_FAILURE() << "value " << i << ": " << a.values[i] << " vs " << b.values[i];
            return;
        }
    EXPECT_EQ(a.skeleton.signature(), b.skeleton.signature());
}

Joint joint(std::string name, int parent, glm::dvec3 offset, std::vector<Channel> channels, int first_channel) {
    Joint j;
    j.name = std::move(name);
    j.parent = parent;
    j.offset = offset;
    j.channels = std::move(channels);
    j.first_channel = first_channel;
    return j;
}

Joint end_site(int parent, glm::dvec3 offset, int first_channel) {
    Joint j = joint("", parent, offset, {}, first_channel);
    j.end_site = true;
    return j;
}

Skeleton arm_skeleton() {
    Skeleton s;
    s.joints = {joint("mixamorig:Hips", -1, {0, 90.25, -1e-7},
                      {Channel::Xposition, Channel::Yposition, Channel::Zposition, Channel::Zrotation,
                       Channel::Xrotation, Channel::Yrotation},
                      0),
                joint("Left Arm", 0, {12.5, 0, 0}, {Channel::Yrotation, Channel::Xrotation}, 6),
                end_site(1, {0.1, 0.2, 0.3}, 8),
                joint("Fixed", 0, {0, -3, 0}, {}, 8),
                joint("Leg", 3, {0, -40, 0}, {Channel::Zrotation}, 8),
                end_site(4, {0, -40, 5}, 9)};
    s.channel_count = 9;
    return s;
}

TEST(FormatNumber, ShortestRoundTripForms) {
    EXPECT_EQ(format_number(0.0), "0");
    EXPECT_EQ(format_number(-0.0), "-0");
    EXPECT_EQ(format_number(90.0), "90");
    EXPECT_EQ(format_number(-2.47945e-15), "-2.47945e-15");
    EXPECT_EQ(format_number(0.1), "0.1");
    EXPECT_EQ(format_number(1.0 / 3.0), "0.3333333333333333");
    EXPECT_EQ(format_number(1e21), "1e+21");
    EXPECT_EQ(format_number(5e-324), "5e-324");
}

TEST(FormatNumber, RefusesNonFinite) {
    EXPECT_THROW(format_number(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
    EXPECT_THROW(format_number(std::numeric_limits<double>::infinity()), std::invalid_argument);
}

TEST(BvhWriter, WritesTheExpectedText) {
    Skeleton s;
    s.joints = {joint("Hips", -1, glm::dvec3(0.0),
                      {Channel::Xposition, Channel::Yposition, Channel::Zposition, Channel::Zrotation,
                       Channel::Yrotation, Channel::Xrotation},
                      0),
                end_site(0, {0, 2.5, 0}, 6)};
    s.channel_count = 6;
    std::ostringstream out;
    write_bvh_header(out, s, 1, 0.008333);
    double row[6] = {1, -2.5, 3e-9, 0, 90, -180};
    write_bvh_frame(out, row, 6);
    EXPECT_EQ(out.str(),
              "HIERARCHY\n"
              "ROOT Hips\n"
              "{\n"
              "\tOFFSET 0 0 0\n"
              "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
              "\tEnd Site\n"
              "\t{\n"
              "\t\tOFFSET 0 2.5 0\n"
              "\t}\n"
              "}\n"
              "MOTION\n"
              "Frames: 1\n"
              "Frame Time: 0.008333\n"
              "1 -2.5 3e-09 0 90 -180\n");
}

TEST(BvhWriter, NestingClosesEveryBody) {
    Clip clip{arm_skeleton(), {0, 0.25}, {}};
    std::string text = write_text(clip);
    EXPECT_NE(text.find("\tJOINT Left Arm\n\t{\n\t\tOFFSET 12.5 0 0\n\t\tCHANNELS 2 Yrotation Xrotation\n"
                        "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0.1 0.2 0.3\n\t\t}\n\t}\n\tJOINT Fixed\n"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("\t\tJOINT Leg\n"), std::string::npos);
}

TEST(BvhWriter, RoundTripIsBitExact) {
    // Random doubles over many magnitudes, including ones with 17 significant
    // digits, subnormals and negative zero.
    Clip clip{arm_skeleton(), {300, 1.0 / 120.0}, {}};
    std::mt19937_64 rng(12345);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::uniform_int_distribution<int> exponent(-320, 300);
    for (long i = 0; i < 300 * 9; ++i) {
        double v = unit(rng) * std::pow(10.0, exponent(rng) / 10.0);
        if (i % 97 == 0) v = -0.0;
        if (i % 89 == 0) v = std::numeric_limits<double>::denorm_min() * double(i);
        if (i % 83 == 0) v = std::numeric_limits<double>::max();
        clip.values.push_back(v);
    }
    std::string text = write_text(clip);
    expect_same_clip(read_text(text), clip);
}

TEST(BvhWriter, WideRowsAreWrittenWhole) {
    // 600 channels is longer than the writer's row buffer.
    Skeleton s;
    for (int j = 0; j < 100; ++j)
        s.joints.push_back(joint("J" + std::to_string(j), j - 1, glm::dvec3(0.0),
                                 {Channel::Xposition, Channel::Yposition, Channel::Zposition, Channel::Xrotation,
                                  Channel::Yrotation, Channel::Zrotation},
                                 6 * j));
    s.channel_count = 600;
    Clip clip{s, {2, 0.5}, {}};
    for (int i = 0; i < 1200; ++i) clip.values.push_back(-1.2345678901234567e-100 * (i + 1));
    expect_same_clip(read_text(write_text(clip)), clip);
}

TEST(BvhWriter, RefusesWhatItCannotWriteFaithfully) {
    std::ostringstream out;
    Skeleton s = arm_skeleton();
    s.joints[4].first_channel = 7;  // channels out of file order
    EXPECT_THROW(write_bvh_header(out, s, 0, 0.1), std::invalid_argument);
    s = arm_skeleton();
    s.joints[2].parent = 0;  // End Site listed after a sibling's subtree began
    s.joints[1].parent = 2;
    EXPECT_THROW(write_bvh_header(out, s, 0, 0.1), std::invalid_argument);
    s = arm_skeleton();
    s.channel_count = 10;
    EXPECT_THROW(write_bvh_header(out, s, 0, 0.1), std::invalid_argument);
    s = arm_skeleton();
    s.joints[3].parent = -1;  // a second root
    EXPECT_THROW(write_bvh_header(out, s, 0, 0.1), std::invalid_argument);
    EXPECT_THROW(write_bvh_header(out, arm_skeleton(), 0, 0.0), std::invalid_argument);
    EXPECT_THROW(write_bvh_header(out, arm_skeleton(), -1, 0.1), std::invalid_argument);
    EXPECT_THROW(write_bvh_header(out, Skeleton{}, 0, 0.1), std::invalid_argument);
}

TEST(BvhWriter, CorpusFilesRoundTripBitExactly) {
    POSESKETCH_REQUIRE_CORPUS();
    // The largest file of each rig folder: parse, write, parse, compare.
    int folders = 0;
    for (const auto& folder : std::filesystem::directory_iterator(testing::corpus_dir())) {
        if (!folder.is_directory()) continue;
        std::filesystem::path largest;
        std::uintmax_t size = 0;
        for (const auto& file : std::filesystem::directory_iterator(folder.path()))
            if (file.path().extension() == ".bvh" && file.file_size() > size) {
                size = file.file_size();
                largest = file.path();
            }
        if (largest.empty()) continue;
        SCOPED_TRACE(largest.string());
        FileSource source(largest.string());
        Clip original = read_clip(source, largest.string());
        ASSERT_GT(original.motion.frame_count, 0);
        Clip again = read_text(write_text(original));
        expect_same_clip(again, original);
        ++folders;
    }
    EXPECT_GE(folders, 7);
}

}  // namespace
}  // namespace posesketch
