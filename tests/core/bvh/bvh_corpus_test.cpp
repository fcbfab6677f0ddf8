#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "base/sha256.h"
#include "bvh/bvh_reader.h"
#include "test_data.h"

namespace posesketch {
namespace {

std::vector<std::filesystem::path> corpus_files() {
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(testing::corpus_dir()))
        if (entry.is_regular_file() && entry.path().extension() == ".bvh") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

// The "Frames:" count found by plain text search, independent of the reader.
long frames_line_of(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("Frames:", 0) == 0) return std::stol(line.substr(7));
    return -1;
}

TEST(BvhCorpus, EveryFileParsesWithAsManyRowsAsAnnounced) {
    POSESKETCH_REQUIRE_CORPUS();
    auto files = corpus_files();
    ASSERT_FALSE(files.empty());
    long total_rows = 0;
    std::set<std::string> signatures;
    for (const auto& file : files) {
        SCOPED_TRACE(file.string());
        try {
            FileSource source(file.string());
            BvhReader reader(source, file.string());
            const Skeleton& skeleton = reader.read_header();
            ASSERT_GT(skeleton.channel_count, 0);
            std::vector<double> row(std::size_t(skeleton.channel_count));
            long rows = 0;
            while (reader.next_frame(row.data())) ++rows;
            EXPECT_EQ(rows, reader.motion().frame_count);
            EXPECT_EQ(rows, frames_line_of(file));
            EXPECT_GT(reader.motion().frame_time, 0.0);
            total_rows += rows;
            signatures.insert(skeleton.signature());
        } catch (const std::exception& e) {
            ADD_FAILURE() << e.what();
        }
    }
    // MANIFEST.md: 375 clips, 82,286 frames, about ten skeleton layouts.
    EXPECT_EQ(files.size(), 375u);
    EXPECT_EQ(total_rows, 82286);
    EXPECT_GE(signatures.size(), 5u);
}

TEST(BvhCorpus, KnownRigsHaveTheirDocumentedLayout) {
    POSESKETCH_REQUIRE_CORPUS();
    struct Expected {
        const char* folder;
        std::size_t named_joints;
        const char* root_channels;
        const char* second_channels;  // of joint 1
    };
    // From MANIFEST.md.
    const Expected rigs[] = {
        {"bandai-namco-1", 22, "Xposition Yposition Zposition Zrotation Xrotation Yrotation",
         "Xposition Yposition Zposition Zrotation Xrotation Yrotation"},
        {"cmu-mb", 31, "Xposition Yposition Zposition Zrotation Yrotation Xrotation", "Zrotation Yrotation Xrotation"},
        {"xia-style", 31, "Xposition Yposition Zposition Zrotation Yrotation Xrotation", "Zrotation Yrotation Xrotation"},
    };
    for (const Expected& rig : rigs) {
        std::filesystem::path first;
        for (const auto& f : std::filesystem::directory_iterator(testing::corpus_dir() / rig.folder))
            if (f.path().extension() == ".bvh" && (first.empty() || f.path() < first)) first = f.path();
        ASSERT_FALSE(first.empty()) << rig.folder;
        FileSource source(first.string());
        BvhReader reader(source, first.string());
        const Skeleton& s = reader.read_header();
        std::size_t named = std::count_if(s.joints.begin(), s.joints.end(), [](const Joint& j) { return !j.end_site; });
        EXPECT_EQ(named, rig.named_joints) << first;
        EXPECT_EQ(s.channel_list(0), rig.root_channels) << first;
        EXPECT_EQ(s.channel_list(1), rig.second_channels) << first;
    }
}

TEST(BvhCorpus, HashingWhileParsingMatchesHashingTheFile) {
    POSESKETCH_REQUIRE_CORPUS();
    auto files = corpus_files();
    ASSERT_FALSE(files.empty());
    const auto& file = files.front();
    FileSource inner(file.string());
    HashingSource hashing(inner);
    BvhReader reader(hashing, file.string());
    const Skeleton& skeleton = reader.read_header();
    std::vector<double> row(std::size_t(skeleton.channel_count));
    while (reader.next_frame(row.data())) {
    }
    std::ifstream in(file, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    Sha256 direct;
    direct.update(bytes.data(), bytes.size());
    EXPECT_EQ(hashing.bytes(), bytes.size());
    EXPECT_EQ(hashing.hex_digest(), direct.hex_digest());
}

TEST(FileSource, MissingFileGivesAClearError) {
    try {
        FileSource source("/nonexistent/dir/clip.bvh");
        FAIL() << "opened a file that does not exist";
    } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "/nonexistent/dir/clip.bvh: cannot open: No such file or directory");
    }
}

}  // namespace
}  // namespace posesketch
