// The files a run imports, in a deterministic order.
#pragma once

#include <string>
#include <vector>

namespace posesketch {

struct FileList {
    std::vector<std::string> files;   // in import order
    std::vector<std::string> errors;  // "path: reason" for paths that could not be listed
    // Directories given that hold no *.bvh file anywhere below them.
    std::vector<std::string> empty_directories;
};

// Paths in the order given; a directory contributes its *.bvh files (any
// case), searched recursively, following symbolic links, and sorted by path.
// Each directory is entered once and each file listed once, however many
// paths lead to them (by device and inode): links to "." or to a parent end
// no walk in a loop, and a file reached twice is imported once, under the
// first of its paths in this order.
FileList list_bvh_files(const std::vector<std::string>& paths);

}  // namespace posesketch
