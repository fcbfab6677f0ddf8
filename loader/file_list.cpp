#include "file_list.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <set>
#include <system_error>
#include <utility>

#include <sys/stat.h>

namespace posesketch {

namespace {

namespace fs = std::filesystem;

bool has_bvh_extension(const fs::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; });
    return ext == ".bvh";
}

// What a path is, through any symbolic links, for telling files and
// directories apart by more than their names.
using FileId = std::pair<dev_t, ino_t>;

struct Found {
    std::string path;
    FileId id;
};

class Walk {
public:
    Walk(std::set<FileId>& entered, std::vector<std::string>& errors) : entered_(entered), errors_(errors) {}

    // Every *.bvh regular file below root, entering each directory once. An
    // explicit stack instead of recursion: a tree may be deeper than a stack.
    std::vector<Found> bvh_files(const std::string& root, FileId root_id) {
        std::vector<Found> found;
        std::vector<std::pair<std::string, FileId>> pending{{root, root_id}};
        while (!pending.empty()) {
            auto [dir, id] = std::move(pending.back());
            pending.pop_back();
            if (!entered_.insert(id).second) continue;  // reached again: a link to it, or a loop
            std::vector<std::string> entries;
            std::error_code error;
            for (fs::directory_iterator it(dir, error), end; !error && it != end; it.increment(error))
                entries.push_back(it->path().string());
            if (error) errors_.push_back(dir + ": " + error.message());
            // Reverse order onto the stack, so that directories are entered
            // in name order: which of two paths to a directory is kept does
            // not depend on the file system's listing order.
            std::sort(entries.begin(), entries.end(), std::greater<>());
            for (const std::string& entry : entries) {
                struct stat st;
                if (::stat(entry.c_str(), &st) != 0) continue;  // a broken link, or gone
                if (S_ISDIR(st.st_mode))
                    pending.emplace_back(entry, FileId{st.st_dev, st.st_ino});
                else if (S_ISREG(st.st_mode) && has_bvh_extension(entry))
                    found.push_back({entry, FileId{st.st_dev, st.st_ino}});
            }
        }
        return found;
    }

private:
    std::set<FileId>& entered_;
    std::vector<std::string>& errors_;
};

}  // namespace

FileList list_bvh_files(const std::vector<std::string>& paths) {
    FileList list;
    std::set<FileId> entered;  // directories
    std::set<FileId> listed;   // files
    Walk walk(entered, list.errors);
    for (const std::string& path : paths) {
        struct stat st;
        if (::stat(path.c_str(), &st) != 0) {
            list.errors.push_back(path + ": " +
                                  (errno == ENOENT ? std::string("no such file or directory") : std::strerror(errno)));
            continue;
        }
        const FileId id{st.st_dev, st.st_ino};
        if (!S_ISDIR(st.st_mode)) {
            // Named explicitly: listed whatever it is, and refused at its
            // turn with the reason if it is not a regular file.
            if (listed.insert(id).second) list.files.push_back(path);
            continue;
        }
        const bool entered_before = entered.count(id) > 0;
        std::vector<Found> found = walk.bvh_files(path, id);
        if (found.empty() && !entered_before) list.empty_directories.push_back(path);
        // Byte order of the whole path, so that every machine lists the same order.
        std::sort(found.begin(), found.end(), [](const Found& a, const Found& b) { return a.path < b.path; });
        for (Found& f : found)
            if (listed.insert(f.id).second) list.files.push_back(std::move(f.path));
    }
    return list;
}

}  // namespace posesketch
