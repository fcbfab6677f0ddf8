#include "base/byte_source.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <sys/stat.h>

#include "test_data.h"

namespace posesketch {
namespace {

namespace fs = std::filesystem;

std::string read_all(ByteSource& source) {
    std::string out;
    char buf[7];  // small, so that several reads make up the text
    for (std::size_t n; (n = source.read(buf, sizeof buf)) > 0;) out.append(buf, n);
    return out;
}

std::string open_error(const std::string& path) {
    try {
        FileSource source(path);
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "(opened)";
}

TEST(MemorySource, GivesItsBytesThenNothing) {
    MemorySource source("HIERARCHY\nROOT Hips\n");
    EXPECT_EQ(read_all(source), "HIERARCHY\nROOT Hips\n");
    char c;
    EXPECT_EQ(source.read(&c, 1), 0u);
}

class FileSourceTest : public ::testing::Test {
protected:
    void SetUp() override { dir_ = testing::fresh_temp_dir("byte-source"); }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
};

TEST_F(FileSourceTest, ReadsARegularFileAndKnowsItsSize) {
    const fs::path path = dir_ / "clip.bvh";
    std::ofstream(path) << "HIERARCHY\nROOT Hips\n";
    FileSource source(path.string());
    EXPECT_EQ(source.size(), 20u);
    EXPECT_EQ(read_all(source), "HIERARCHY\nROOT Hips\n");
    // Through a symbolic link, too: it names a regular file.
    fs::create_symlink(path, dir_ / "link.bvh");
    FileSource linked((dir_ / "link.bvh").string());
    EXPECT_EQ(read_all(linked), "HIERARCHY\nROOT Hips\n");
}

// Opening a FIFO blocks until a writer comes, reading a terminal until input
// comes: each is refused before it is opened for reading.
TEST_F(FileSourceTest, RefusesWhatIsNotARegularFile) {
    const fs::path fifo = dir_ / "pipe.bvh";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_EQ(open_error(fifo.string()), fifo.string() + ": not a regular file but a FIFO (named pipe)");
    EXPECT_EQ(open_error("/dev/null"), "/dev/null: not a regular file but a character device");
    EXPECT_EQ(open_error(dir_.string()), dir_.string() + ": not a regular file but a directory");
    fs::create_symlink(fifo, dir_ / "to_pipe.bvh");
    EXPECT_EQ(open_error((dir_ / "to_pipe.bvh").string()),
              (dir_ / "to_pipe.bvh").string() + ": not a regular file but a FIFO (named pipe)");
}

TEST_F(FileSourceTest, MissingFileAndNulInThePath) {
    EXPECT_EQ(open_error((dir_ / "missing.bvh").string()),
              (dir_ / "missing.bvh").string() + ": cannot open: No such file or directory");
    std::ofstream(dir_ / "good.bvh") << "HIERARCHY\n";
    EXPECT_EQ(open_error((dir_ / "good.bvh").string() + std::string(1, '\0') + "junk"),
              "cannot open a path that holds a NUL byte");
}

}  // namespace
}  // namespace posesketch
