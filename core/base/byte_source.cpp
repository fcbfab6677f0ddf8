#include "base/byte_source.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#ifndef POSESKETCH_NO_FILE_ACCESS
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#endif

namespace posesketch {

std::size_t MemorySource::read(char* buf, std::size_t n) {
    std::size_t count = std::min(n, data_.size() - pos_);
    if (count) std::memcpy(buf, data_.data() + pos_, count);
    pos_ += count;
    return count;
}

#ifndef POSESKETCH_NO_FILE_ACCESS
const char* file_kind(unsigned mode) {
    if (S_ISREG(mode)) return "a regular file";
    if (S_ISDIR(mode)) return "a directory";
    if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISSOCK(mode)) return "a socket";
    return "not a file";
}

namespace {

[[noreturn]] void refuse(const std::string& path, unsigned mode) {
    throw std::runtime_error(path + ": not a regular file but " + file_kind(mode));
}

}  // namespace

FileSource::FileSource(const std::string& path) : path_(path) {
    // open() would block on a FIFO with no writer, and reading a terminal
    // waits for input, so the kind of file is checked before opening it...
    if (path.find('\0') != std::string::npos)
        throw std::runtime_error("cannot open a path that holds a NUL byte");
    struct stat named;
    if (::stat(path.c_str(), &named) != 0) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
    if (!S_ISREG(named.st_mode)) refuse(path, named.st_mode);
    // ...and again on what was opened, which may have been swapped meanwhile;
    // O_NONBLOCK keeps even that open from blocking.
    fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd_ < 0) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
    struct stat opened {};
    if (::fstat(fd_, &opened) != 0) {
        const int error = errno;
        ::close(fd_);
        throw std::runtime_error(path + ": cannot open: " + std::strerror(error));
    }
    if (!S_ISREG(opened.st_mode)) {
        ::close(fd_);
        refuse(path, opened.st_mode);
    }
    const int flags = ::fcntl(fd_, F_GETFL);
    if (flags >= 0) ::fcntl(fd_, F_SETFL, flags & ~O_NONBLOCK);
    size_ = static_cast<std::uint64_t>(opened.st_size);
}

FileSource::~FileSource() {
    if (fd_ >= 0) ::close(fd_);
}

std::size_t FileSource::read(char* buf, std::size_t n) {
    for (;;) {
        const ssize_t got = ::read(fd_, buf, n);
        if (got >= 0) return static_cast<std::size_t>(got);
        if (errno != EINTR) throw std::runtime_error(path_ + ": cannot read: " + std::strerror(errno));
    }
}
#endif

}  // namespace posesketch
