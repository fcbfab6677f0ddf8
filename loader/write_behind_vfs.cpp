#include "write_behind_vfs.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <mutex>

namespace posesketch {

namespace {

constexpr const char* kVfsName = "posesketch-write-behind";

// How many bytes written to a file since the last request make the next one:
// a system call per 16 pages of 16 KiB. Small requests keep the disk busier
// than large ones: the database's last fsync waited 12-21 ms after 256 KiB
// requests, 31-38 ms after 1 or 4 MiB ones and 54-69 ms without any (60 MB
// file, three runs each on a loaded machine).
constexpr sqlite3_int64 kWriteBehindBytes = 256 << 10;

std::atomic<std::uint64_t> requests{0};

sqlite3_vfs* unix_vfs = nullptr;
sqlite3_vfs vfs;

// The unix VFS's own file first, as its methods expect; what this VFS keeps
// about the file after it. The unix file's descriptor is found where the
// unix VFS keeps it (struct unixFile: methods, VFS, inode, then the
// descriptor, unchanged since SQLite 3.7) and used only once fstat() has
// shown it is the very file opened; otherwise the file is only forwarded.
// A descriptor of this VFS's own would not do: closing any descriptor of a
// file drops every POSIX lock the process holds on it, SQLite's included
// (another connection of the process may hold them).
struct UnixFilePrefix {
    const sqlite3_io_methods* methods;
    sqlite3_vfs* vfs;
    void* inode;
    int fd;
};

struct WriteBehindFile {
    sqlite3_file base;  // base.pMethods: this VFS's methods
    int fd = -1;        // -1: never asks for write-back
    sqlite3_int64 pending_from = 0;  // bytes written since the last request,
    sqlite3_int64 pending_to = 0;    // as one range
    sqlite3_file* real() { return reinterpret_cast<sqlite3_file*>(this + 1); }
};

WriteBehindFile* of(sqlite3_file* file) { return reinterpret_cast<WriteBehindFile*>(file); }
sqlite3_file* real(sqlite3_file* file) { return of(file)->real(); }

void note_write(WriteBehindFile* file, sqlite3_int64 offset, int amount) {
    if (file->fd < 0) return;
    const sqlite3_int64 end = offset + amount;
    if (file->pending_to == file->pending_from) {
        file->pending_from = offset;
        file->pending_to = end;
    } else {
        file->pending_from = std::min(file->pending_from, offset);
        file->pending_to = std::max(file->pending_to, end);
    }
    if (file->pending_to - file->pending_from < kWriteBehindBytes) return;
    // Starts the write-back of the range's dirty pages and returns; an error
    // only means the fsync will do it all.
    if (sync_file_range(file->fd, file->pending_from, file->pending_to - file->pending_from, SYNC_FILE_RANGE_WRITE) == 0)
        requests.fetch_add(1, std::memory_order_relaxed);
    file->pending_from = file->pending_to = 0;
}

int close_file(sqlite3_file* file) {
    const int rc = real(file)->pMethods->xClose(real(file));
    of(file)->~WriteBehindFile();
    return rc;
}
int read_file(sqlite3_file* file, void* buffer, int amount, sqlite3_int64 offset) {
    return real(file)->pMethods->xRead(real(file), buffer, amount, offset);
}
int write_file(sqlite3_file* file, const void* buffer, int amount, sqlite3_int64 offset) {
    const int rc = real(file)->pMethods->xWrite(real(file), buffer, amount, offset);
    if (rc == SQLITE_OK) note_write(of(file), offset, amount);
    return rc;
}
int truncate_file(sqlite3_file* file, sqlite3_int64 size) {
    of(file)->pending_to = std::min(of(file)->pending_to, size);
    of(file)->pending_from = std::min(of(file)->pending_from, of(file)->pending_to);
    return real(file)->pMethods->xTruncate(real(file), size);
}
int sync_file(sqlite3_file* file, int flags) {
    const int rc = real(file)->pMethods->xSync(real(file), flags);
    if (rc == SQLITE_OK) of(file)->pending_from = of(file)->pending_to = 0;
    return rc;
}
int file_size(sqlite3_file* file, sqlite3_int64* size) { return real(file)->pMethods->xFileSize(real(file), size); }
int lock(sqlite3_file* file, int level) { return real(file)->pMethods->xLock(real(file), level); }
int unlock(sqlite3_file* file, int level) { return real(file)->pMethods->xUnlock(real(file), level); }
int check_reserved_lock(sqlite3_file* file, int* out) {
    return real(file)->pMethods->xCheckReservedLock(real(file), out);
}
int file_control(sqlite3_file* file, int op, void* arg) {
    return real(file)->pMethods->xFileControl(real(file), op, arg);
}
int sector_size(sqlite3_file* file) { return real(file)->pMethods->xSectorSize(real(file)); }
int device_characteristics(sqlite3_file* file) { return real(file)->pMethods->xDeviceCharacteristics(real(file)); }
int shm_map(sqlite3_file* file, int region, int size, int extend, void volatile** out) {
    return real(file)->pMethods->xShmMap(real(file), region, size, extend, out);
}
int shm_lock(sqlite3_file* file, int offset, int n, int flags) {
    return real(file)->pMethods->xShmLock(real(file), offset, n, flags);
}
void shm_barrier(sqlite3_file* file) { real(file)->pMethods->xShmBarrier(real(file)); }
int shm_unmap(sqlite3_file* file, int delete_flag) { return real(file)->pMethods->xShmUnmap(real(file), delete_flag); }
int fetch(sqlite3_file* file, sqlite3_int64 offset, int amount, void** out) {
    return real(file)->pMethods->xFetch(real(file), offset, amount, out);
}
int unfetch(sqlite3_file* file, sqlite3_int64 offset, void* page) {
    return real(file)->pMethods->xUnfetch(real(file), offset, page);
}

const sqlite3_io_methods io_methods = {
    3,     close_file, read_file,   write_file, truncate_file, sync_file,   file_size,
    lock,  unlock,     check_reserved_lock,     file_control,  sector_size, device_characteristics,
    shm_map, shm_lock, shm_barrier, shm_unmap, fetch,         unfetch,
};

// The unix file's descriptor, when it is the file at path; -1 otherwise.
int descriptor_of(sqlite3_file* unix_file, const char* path) {
    if (!path) return -1;
    const int fd = reinterpret_cast<UnixFilePrefix*>(unix_file)->fd;
    struct stat opened {}, named {};
    if (fd < 0 || fstat(fd, &opened) != 0 || stat(path, &named) != 0) return -1;
    if (opened.st_dev != named.st_dev || opened.st_ino != named.st_ino || !S_ISREG(opened.st_mode)) return -1;
    return fd;
}

int open_file(sqlite3_vfs*, sqlite3_filename name, sqlite3_file* file, int flags, int* out_flags) {
    auto* wrapped = new (file) WriteBehindFile;
    wrapped->base.pMethods = nullptr;
    const int rc = unix_vfs->xOpen(unix_vfs, name, wrapped->real(), flags, out_flags);
    if (wrapped->real()->pMethods == nullptr) {
        wrapped->~WriteBehindFile();
        return rc;
    }
    wrapped->base.pMethods = &io_methods;
    // The two files an import writes in bulk; journals and temporary files
    // are left as they are.
    if (rc == SQLITE_OK && (flags & (SQLITE_OPEN_MAIN_DB | SQLITE_OPEN_WAL)) &&
        unix_vfs->szOsFile >= static_cast<int>(sizeof(UnixFilePrefix)))
        wrapped->fd = descriptor_of(wrapped->real(), name);
    return rc;
}

}  // namespace

std::uint64_t write_behind_requests() { return requests.load(std::memory_order_relaxed); }

const char* write_behind_vfs() {
    static std::once_flag once;
    static bool registered = false;
    std::call_once(once, [] {
        unix_vfs = sqlite3_vfs_find("unix");
        if (!unix_vfs || unix_vfs->iVersion < 3) return;
        // Everything but opening a file is the unix VFS's own, which reads of
        // its sqlite3_vfs only what is copied here (mxPathname).
        vfs = *unix_vfs;
        vfs.szOsFile = static_cast<int>(sizeof(WriteBehindFile)) + unix_vfs->szOsFile;
        vfs.zName = kVfsName;
        vfs.pNext = nullptr;
        vfs.xOpen = open_file;
        registered = sqlite3_vfs_register(&vfs, 0) == SQLITE_OK;
    });
    return registered ? kVfsName : nullptr;
}

}  // namespace posesketch
