#include "bvh_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <sys/resource.h>

namespace posesketch {
namespace {

struct Parsed {
    Skeleton skeleton;
    MotionHeader motion;
    std::vector<std::vector<double>> frames;
    std::vector<long> lines;
};

Parsed parse(const std::string& text, const std::string& path = "clip.bvh") {
    MemorySource source(text);
    BvhReader reader(source, path);
    Parsed out;
    out.skeleton = reader.read_header();
    out.motion = reader.motion();
    std::vector<double> row(std::size_t(out.skeleton.channel_count));
    while (reader.next_frame(row.data())) {
        out.frames.push_back(row);
        out.lines.push_back(reader.line());
    }
    return out;
}

// The full what() of the error parsing `text` raises, or "no error".
std::string error_of(const std::string& text) {
    try {
        parse(text, "bad.bvh");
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

}  // namespace
}  // namespace posesketch
