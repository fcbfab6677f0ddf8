#include "bvh/skeleton.h"

#include <gtest/gtest.h>

#include <string>

#include "base/sha256.h"
#include "bvh/bvh_reader.h"

namespace posesketch {
namespace {

Skeleton read_skeleton(const std::string& text) {
    MemorySource source(text);
    BvhReader reader(source, "rig.bvh");
    return reader.read_header();
}

const char* const kRig =
    "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n"
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "\tJOINT Spine\n\t{\n\t\tOFFSET 0 5.5 0\n\t\tCHANNELS 3 Zrotation Yrotation Xrotation\n"
    "\t\tJOINT Head\n\t\t{\n\t\t\tOFFSET 0 3 0\n\t\t\tCHANNELS 0\n"
    "\t\t\tEnd Site\n\t\t\t{\n\t\t\t\tOFFSET 0 1 0\n\t\t\t}\n\t\t}\n\t}\n"
    "\tJOINT Leg\n\t{\n\t\tOFFSET 1 -1 0\n\t\tCHANNELS 1 Xrotation\n\t}\n}\n"
    "MOTION\nFrames: 0\nFrame Time: 0.1\n";

TEST(Channel, NamesAxesAndKinds) {
    EXPECT_STREQ(channel_name(Channel::Xposition), "Xposition");
    EXPECT_STREQ(channel_name(Channel::Zrotation), "Zrotation");
    EXPECT_EQ(channel_axis(Channel::Yposition), 1);
    EXPECT_EQ(channel_axis(Channel::Zrotation), 2);
    EXPECT_EQ(channel_axis(Channel::Xrotation), 0);
    EXPECT_TRUE(is_rotation(Channel::Yrotation));
    EXPECT_FALSE(is_rotation(Channel::Zposition));
}

TEST(Channel, FromItsNameInAnyCase) {
    EXPECT_EQ(channel_from_name("Xposition"), Channel::Xposition);
    EXPECT_EQ(channel_from_name("ZROTATION"), Channel::Zrotation);
    EXPECT_EQ(channel_from_name("yrotation"), Channel::Yrotation);
    EXPECT_FALSE(channel_from_name("Xrot"));
    EXPECT_FALSE(channel_from_name(""));
    EXPECT_FALSE(channel_from_name("Xrotation "));
}

TEST(Skeleton, FindAndChannelList) {
    Skeleton s = read_skeleton(kRig);
    ASSERT_EQ(s.joints.size(), 5u);
    EXPECT_EQ(s.find("Hips"), 0);
    EXPECT_EQ(s.find("Head"), 2);
    EXPECT_EQ(s.find("Leg"), 4);
    EXPECT_EQ(s.find("head"), -1);
    EXPECT_EQ(s.find(""), -1);  // End Sites are never found
    EXPECT_EQ(s.channel_list(0), "Xposition Yposition Zposition Zrotation Xrotation Yrotation");
    EXPECT_EQ(s.channel_list(1), "Zrotation Yrotation Xrotation");
    EXPECT_EQ(s.channel_list(2), "");
    EXPECT_EQ(s.channel_list(3), "");
}

TEST(Skeleton, SignatureIsTheHashOfTheCanonicalText) {
    Skeleton s = read_skeleton(
        "HIERARCHY\nROOT Hips\n{\n OFFSET 0 1.5 -0\n CHANNELS 3 Xposition Yposition Zrotation\n"
        " End Site\n {\n  OFFSET 0 2 0\n }\n}\nMOTION\nFrames: 0\nFrame Time: 1\n");
    // Worked out by hand from the canonical form documented in skeleton.cpp.
    std::string text =
        "posesketch-skeleton-v1\n"
        "joint 4:Hips parent -1 offset 0 1.5 -0 channels 3 Xposition Yposition Zrotation\n"
        "end 0: parent 0 offset 0 2 0 channels 0\n";
    Sha256 sha;
    sha.update(text.data(), text.size());
    EXPECT_EQ(s.signature(), sha.hex_digest());
}

TEST(Skeleton, SignatureDependsOnEveryPart) {
    const std::string base = kRig;
    const std::string signature = read_skeleton(base).signature();
    EXPECT_EQ(signature.size(), 64u);
    // The same rig with other white space, line endings and a motion section
    // shares the signature.
    std::string spaced = base;
    for (std::size_t at = 0; (at = spaced.find('\t', at)) != std::string::npos;) spaced.replace(at, 1, "  ");
    EXPECT_EQ(read_skeleton(spaced).signature(), signature);

    auto changed = [&](const std::string& from, const std::string& to) {
        std::string text = base;
        std::size_t at = text.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        text.replace(at, from.size(), to);
        return read_skeleton(text).signature();
    };
    EXPECT_NE(changed("JOINT Spine", "JOINT Spine1"), signature);                     // a name
    EXPECT_NE(changed("OFFSET 0 5.5 0", "OFFSET 0 5.5000001 0"), signature);          // an offset
    EXPECT_NE(changed("CHANNELS 3 Zrotation Yrotation Xrotation",
                      "CHANNELS 3 Zrotation Xrotation Yrotation"), signature);         // channel order
    EXPECT_NE(changed("CHANNELS 0", "CHANNELS 1 Yrotation"), signature);               // channel count
    EXPECT_NE(changed("\t\t\tOFFSET 0 1 0", "\t\t\tOFFSET 0 1.25 0"), signature);      // an End Site
    // Leg moved from under Hips to under Spine: same joints, other parents.
    EXPECT_NE(changed("\t}\n\tJOINT Leg\n\t{\n\t\tOFFSET 1 -1 0\n\t\tCHANNELS 1 Xrotation\n\t}\n",
                      "\tJOINT Leg\n\t{\n\t\tOFFSET 1 -1 0\n\t\tCHANNELS 1 Xrotation\n\t}\n\t}\n"),
              signature);
}

}  // namespace
}  // namespace posesketch
