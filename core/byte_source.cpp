#include "byte_source.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace posesketch {

std::size_t MemorySource::read(char* buf, std::size_t n) {
    std::size_t count = std::min(n, data_.size() - pos_);
    if (count) std::memcpy(buf, data_.data() + pos_, count);
    pos_ += count;
    return count;
}

#ifndef POSESKETCH_NO_FILE_ACCESS
FileSource::FileSource(const std::string& path) : path_(path) {
    file_ = std::fopen(path.c_str(), "rb");
    if (!file_) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
    // The reader asks for large blocks itself; stdio's own buffer would only
    // add a copy.
    std::setvbuf(file_, nullptr, _IONBF, 0);
}

FileSource::~FileSource() {
    if (file_) std::fclose(file_);
}

std::size_t FileSource::read(char* buf, std::size_t n) {
    std::size_t got = std::fread(buf, 1, n, file_);
    if (got == 0 && std::ferror(file_))
        throw std::runtime_error(path_ + ": cannot read: " + std::strerror(errno));
    return got;
}
#endif

}  // namespace posesketch
