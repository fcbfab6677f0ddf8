#include "file_list.h"

#include <algorithm>
#include <filesystem>
#include <system_error>

namespace posesketch {

namespace {

bool has_bvh_extension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; });
    return ext == ".bvh";
}

}  // namespace

FileList list_bvh_files(const std::vector<std::string>& paths) {
    namespace fs = std::filesystem;
    FileList list;
    for (const std::string& path : paths) {
        std::error_code error;
        const fs::file_status status = fs::status(path, error);
        if (!fs::exists(status)) {
            list.errors.push_back(path + ": no such file or directory");
            continue;
        }
        if (error) {
            list.errors.push_back(path + ": " + error.message());
            continue;
        }
        if (!fs::is_directory(status)) {
            list.files.push_back(path);
            continue;
        }
        std::vector<std::string> found;
        fs::recursive_directory_iterator it(path, fs::directory_options::follow_directory_symlink, error), end;
        for (; !error && it != end; it.increment(error)) {
            std::error_code file_error;
            if (it->is_regular_file(file_error) && has_bvh_extension(it->path())) found.push_back(it->path().string());
        }
        if (error) list.errors.push_back(path + ": " + error.message());
        // Byte order of the whole path, so that every machine lists the same order.
        std::sort(found.begin(), found.end());
        list.files.insert(list.files.end(), found.begin(), found.end());
    }
    return list;
}

}  // namespace posesketch
