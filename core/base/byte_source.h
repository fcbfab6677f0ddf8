// Where a parser's bytes come from. Parsers read through this interface, never
// from a path, so that tests and fuzzers can hand them a buffer and a server
// build can leave file access out entirely.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace posesketch {

class ByteSource {
public:
    virtual ~ByteSource() = default;
    // Copies up to n bytes into buf; returns how many, 0 only at the end.
    virtual std::size_t read(char* buf, std::size_t n) = 0;
};

class MemorySource final : public ByteSource {
public:
    explicit MemorySource(std::string_view data) : data_(data) {}
    std::size_t read(char* buf, std::size_t n) override;

private:
    std::string_view data_;
    std::size_t pos_ = 0;
};

#ifndef POSESKETCH_NO_FILE_ACCESS
// Reads a regular file. Anything else is refused before a byte is read: a
// FIFO or a terminal would block the caller forever, a device or a directory
// is never a clip. Throws std::runtime_error "path: reason" ("cannot open:
// No such file or directory", "not a regular file but a FIFO (named pipe)").
class FileSource final : public ByteSource {
public:
    explicit FileSource(const std::string& path);
    ~FileSource() override;
    FileSource(const FileSource&) = delete;
    FileSource& operator=(const FileSource&) = delete;
    std::size_t read(char* buf, std::size_t n) override;
    // The file's size when it was opened.
    std::uint64_t size() const { return size_; }

private:
    int fd_ = -1;
    std::uint64_t size_ = 0;
    std::string path_;
};

// What a file that is not a regular one is, for messages: "a directory",
// "a FIFO (named pipe)", ...; mode as stat() gives it.
const char* file_kind(unsigned mode);
#endif

}  // namespace posesketch
