// The side file a new database is built in: when a path counts as having no
// database, the rename into place that never replaces, and what is left
// behind when it is not published.
#include "new_database_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "test_data.h"

namespace posesketch {
namespace {

namespace fs = std::filesystem;
using posesketch::testing::fresh_temp_dir;

void write(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

std::string read(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    return bytes.str();
}

class NewDatabaseFileTest : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fresh_temp_dir("new-database");
        db_ = (dir_ / "library.db").string();
    }
    void TearDown() override { fs::remove_all(dir_); }

    fs::path dir_;
    std::string db_;
};

TEST_F(NewDatabaseFileTest, AbsentOnlyWhenNoFileWalOrJournalHasTheName) {
    EXPECT_TRUE(NewDatabaseFile::absent(db_));
    EXPECT_FALSE(NewDatabaseFile::absent(""));
    EXPECT_FALSE(NewDatabaseFile::absent(":memory:"));
    for (const char* suffix : {"", "-wal", "-journal"}) {
        write(db_ + suffix, "x");
        EXPECT_FALSE(NewDatabaseFile::absent(db_)) << "with " << db_ << suffix;
        fs::remove(db_ + suffix);
    }
    // A link to nothing: SQLite would create the file it names.
    fs::create_symlink(dir_ / "elsewhere.db", db_);
    EXPECT_FALSE(NewDatabaseFile::absent(db_));
    fs::remove(db_);
    // In a directory that does not exist: the usual path reports the error.
    EXPECT_TRUE(NewDatabaseFile::absent((dir_ / "no-such-dir" / "x.db").string()));
    EXPECT_TRUE(NewDatabaseFile::absent(db_));
}

TEST_F(NewDatabaseFileTest, SideFileIsBesideTheDatabaseUnderThisProcessId) {
    const NewDatabaseFile side(db_);
    EXPECT_EQ(side.path(), db_ + ".new-" + std::to_string(static_cast<long>(::getpid())));
}

TEST_F(NewDatabaseFileTest, PublishRenamesTheSideFileIntoPlace) {
    NewDatabaseFile side(db_);
    write(side.path(), "whole database");
    ASSERT_TRUE(side.publish());
    EXPECT_EQ(read(db_), "whole database");
    EXPECT_FALSE(fs::exists(side.path()));
}

TEST_F(NewDatabaseFileTest, PublishNeverReplacesADatabaseThatAppearedMeanwhile) {
    {
        NewDatabaseFile side(db_);
        write(side.path(), "mine");
        write(db_, "another loader's");
        EXPECT_FALSE(side.publish());
        EXPECT_EQ(read(db_), "another loader's");
        EXPECT_TRUE(fs::exists(side.path()));
    }
    EXPECT_EQ(read(db_), "another loader's");
    EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1) << "the side file is left";
}

TEST_F(NewDatabaseFileTest, UnpublishedSideFileGoesWithItsWalShmAndJournal) {
    {
        NewDatabaseFile side(db_);
        for (const char* suffix : {"", "-wal", "-shm", "-journal"}) write(side.path() + suffix, "x");
    }
    EXPECT_TRUE(fs::is_empty(dir_));
    EXPECT_FALSE(fs::exists(db_));
}

TEST_F(NewDatabaseFileTest, PublishedDatabaseKeepsItsNameAndLosesTheSideShm) {
    {
        NewDatabaseFile side(db_);
        write(side.path(), "db");
        write(side.path() + "-shm", "shm");
        ASSERT_TRUE(side.publish());
    }
    EXPECT_EQ(read(db_), "db");
    EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(NewDatabaseFileTest, ASideFileLeftByAnEarlierProcessOfThisIdIsStartedOver) {
    const std::string stale = db_ + ".new-" + std::to_string(static_cast<long>(::getpid()));
    write(stale, "left by a crash");
    write(stale + "-journal", "and its journal");
    const NewDatabaseFile side(db_);
    EXPECT_FALSE(fs::exists(side.path()));
    EXPECT_FALSE(fs::exists(side.path() + "-journal"));
}

TEST_F(NewDatabaseFileTest, PublishFailsWhenTheSideFileIsMissing) {
    NewDatabaseFile side(db_);
    EXPECT_FALSE(side.publish());
    EXPECT_FALSE(fs::exists(db_));
}

// The id of a process that has ended (a child, waited for).
long ended_process_id() {
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    int status = 0;
    ::waitpid(child, &status, 0);
    return static_cast<long>(child);
}

TEST_F(NewDatabaseFileTest, AbandonedSideFilesOfEndedProcessesAreRemovedAndNothingElse) {
    const std::string dead = std::to_string(ended_process_id());
    const std::string alive = std::to_string(static_cast<long>(::getppid()));
    const std::vector<std::string> removed = {"library.db.new-" + dead, "library.db.new-" + dead + "-wal",
                                              "library.db.new-" + dead + "-journal"};
    const std::vector<std::string> kept = {"library.db", "library.db.new-" + alive, "library.db.new-" + dead + "x",
                                           "library.db.new-", "library.db.new-" + dead + "-walx",
                                           "other.db.new-" + dead, "xlibrary.db.new-" + dead};
    for (const auto& name : removed) write(dir_ / name, "x");
    for (const auto& name : kept) write(dir_ / name, "x");
    NewDatabaseFile::remove_abandoned(db_);
    for (const auto& name : removed) EXPECT_FALSE(fs::exists(dir_ / name)) << name;
    for (const auto& name : kept) EXPECT_TRUE(fs::exists(dir_ / name)) << name;
    // This process's own side file is its own business (the constructor's).
    const std::string own = db_ + ".new-" + std::to_string(static_cast<long>(::getpid()));
    write(own, "x");
    NewDatabaseFile::remove_abandoned(db_);
    EXPECT_TRUE(fs::exists(own));
    // A folder that does not exist is no error here.
    NewDatabaseFile::remove_abandoned((dir_ / "none" / "x.db").string());
}

}  // namespace
}  // namespace posesketch
