// A database that does not exist yet gets its first file written into a side
// file beside its path, which is then renamed into place whole.
//
// Why: under WAL (how every import writes, so that readers may search
// meanwhile) each page is written twice, into the WAL as the file imports and
// into the database at the checkpoint, and both files are synced; the switch
// into WAL syncs once more. For a new database nobody can be reading yet, so
// its first file goes into DB.new-PID with the journal in memory (ROLLBACK
// still works) and no syncs: each page is written once. The side file is then
// switched to WAL, synced, and renamed to DB without replacing anything, so
// that DB appears with its first clip whole, as a WAL-mode database like any
// other, and from the same files it has the same bytes whatever --jobs. A
// crash before the rename leaves only the side file, which nothing reads; a
// failure removes it.
#pragma once

#include <string>

namespace posesketch {

class NewDatabaseFile {
public:
    // Whether path names no database yet: no file, and no WAL or rollback
    // journal left by one (SQLite would apply a stray WAL to whatever file
    // appears under that name).
    static bool absent(const std::string& path);

    // Removes the side files of database_path that loaders no longer running
    // left behind (killed before their rename): DB.new-<pid>, and its -wal,
    // -shm and -journal, where no process has that id. A side file that is
    // removed while its loader still writes it (one on another machine, with
    // its own process ids, sharing the folder) costs that loader only its
    // shortcut: its publish() fails and it imports the file the usual way.
    static void remove_abandoned(const std::string& database_path);

    explicit NewDatabaseFile(std::string database_path);
    // Removes the side file, and any -wal, -shm or -journal of it, unless
    // published.
    ~NewDatabaseFile();
    NewDatabaseFile(const NewDatabaseFile&) = delete;
    NewDatabaseFile& operator=(const NewDatabaseFile&) = delete;

    // Where to build it: database_path + ".new-" + this process's id.
    const std::string& path() const { return side_path_; }

    // Syncs the side file (every connection to it closed, in WAL mode) and
    // renames it to the database's path, unless a file has appeared there
    // meanwhile (another loader, a shell) or the file system cannot rename
    // without replacing: false, and the side file is left to the destructor.
    bool publish();

private:
    std::string database_path_;
    std::string side_path_;
    bool published_ = false;
};

}  // namespace posesketch
