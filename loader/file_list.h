// The files a run imports, in a deterministic order.
#pragma once

#include <string>
#include <vector>

namespace posesketch {

struct FileList {
    std::vector<std::string> files;   // in import order
    std::vector<std::string> errors;  // "path: reason" for paths that could not be listed
};

// Paths in the order given; a directory contributes its *.bvh files (any
// case), searched recursively and sorted by path.
FileList list_bvh_files(const std::vector<std::string>& paths);

}  // namespace posesketch
