// Where a parser's bytes come from. Parsers read through this interface, never
// from a path, so that tests and fuzzers can hand them a buffer and a server
// build can leave file access out entirely.
#pragma once

#include <cstddef>
#include <cstdio>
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
// Reads a file. Throws std::runtime_error("path: cannot open: reason").
class FileSource final : public ByteSource {
public:
    explicit FileSource(const std::string& path);
    ~FileSource() override;
    FileSource(const FileSource&) = delete;
    FileSource& operator=(const FileSource&) = delete;
    std::size_t read(char* buf, std::size_t n) override;

private:
    std::FILE* file_ = nullptr;
    std::string path_;
};
#endif

}  // namespace posesketch
