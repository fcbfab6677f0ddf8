#include "new_database_file.h"

#include <cerrno>
#include <cstdio>
#include <filesystem>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

namespace posesketch {

namespace {

// The files SQLite keeps beside a database (the database itself first).
constexpr const char* kFilesOfADatabase[] = {"", "-wal", "-shm", "-journal"};

// Removes path's database and the files beside it; its database itself too
// unless keep_database.
void remove_database_files(const std::string& path, bool keep_database) {
    for (const char* suffix : kFilesOfADatabase)
        if (!(keep_database && *suffix == '\0')) ::unlink((path + suffix).c_str());
}

// Anything under that name, a dangling link included; a name that cannot be
// looked up counts as taken.
bool exists(const std::string& path) {
    struct stat st;
    return ::lstat(path.c_str(), &st) == 0 || errno != ENOENT;
}

// fsync of a file or a directory by path; false when it cannot be opened or synced.
bool sync_path(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return false;
    const bool synced = ::fsync(fd) == 0;
    ::close(fd);
    return synced;
}

std::string parent_directory(const std::string& path) {
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    return parent.empty() ? std::string(".") : parent.string();
}

// rename(from, to) that fails with EEXIST rather than replace what is at `to`.
// Linux's renameat2 where the file system has it, else a hard link (which
// never replaces either) and the old name removed.
bool rename_without_replacing(const std::string& from, const std::string& to) {
    if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_NOREPLACE) == 0) return true;
    if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP) return false;
    if (::link(from.c_str(), to.c_str()) != 0) return false;
    ::unlink(from.c_str());
    return true;
}

// The process id in "<name>.new-<pid>[-wal|-shm|-journal]", or 0 when file is
// not a side file of name.
long side_file_pid(const std::string& file, const std::string& name) {
    const std::string prefix = name + ".new-";
    if (file.compare(0, prefix.size(), prefix) != 0) return 0;
    std::size_t end = prefix.size();
    while (end < file.size() && file[end] >= '0' && file[end] <= '9') ++end;
    if (end == prefix.size() || end - prefix.size() > 18) return 0;
    const std::string rest = file.substr(end);
    for (const char* suffix : kFilesOfADatabase)
        if (rest == suffix) return std::stol(file.substr(prefix.size(), end - prefix.size()));
    return 0;
}

bool process_exists(long pid) { return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH; }

}  // namespace

void NewDatabaseFile::remove_abandoned(const std::string& database_path) {
    const std::filesystem::path path(database_path);
    const std::string name = path.filename().string();
    if (name.empty()) return;
    std::error_code error;
    std::filesystem::directory_iterator entries(parent_directory(database_path), error);
    if (error) return;  // the usual path reports what is wrong with the folder
    for (const auto& entry : entries) {
        const std::string file = entry.path().filename().string();
        const long pid = side_file_pid(file, name);
        if (pid > 0 && pid != static_cast<long>(::getpid()) && !process_exists(pid)) ::unlink(entry.path().c_str());
    }
}

bool NewDatabaseFile::absent(const std::string& path) {
    return !path.empty() && path != ":memory:" && !exists(path) && !exists(path + "-wal") &&
           !exists(path + "-journal");
}

NewDatabaseFile::NewDatabaseFile(std::string database_path)
    : database_path_(std::move(database_path)),
      side_path_(database_path_ + ".new-" + std::to_string(static_cast<long>(::getpid()))) {
    // A side file of this name is one a crashed run of a process with this
    // id left behind: nothing else uses it.
    remove_database_files(side_path_, false);
}

NewDatabaseFile::~NewDatabaseFile() {
    // The side file's -shm outlives its last connection when that closed in
    // WAL mode without removing it; the rest only after a failure (once
    // published, the database is under its own name).
    remove_database_files(side_path_, published_);
}

bool NewDatabaseFile::publish() {
    // Its bytes on the disk before its name is: a crash after the rename
    // must find the whole database under it.
    if (!sync_path(side_path_)) return false;
    if (!rename_without_replacing(side_path_, database_path_)) return false;
    published_ = true;
    // The rename itself, durable with the directory.
    sync_path(parent_directory(database_path_));
    return true;
}

}  // namespace posesketch
