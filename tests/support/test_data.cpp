#include "test_data.h"

#include <array>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <random>
#include <sys/wait.h>

namespace posesketch::testing {

std::filesystem::path fresh_temp_dir(const std::string& tag) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = tag;
    if (info) name += std::string("-") + info->test_suite_name() + "-" + info->name();
    for (char& c : name)
        if (c == '/') c = '_';
    std::random_device rd;
    auto dir = std::filesystem::temp_directory_path() /
               ("posesketch-" + name + "-" + std::to_string(rd()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

std::string extension_host_prefix() {
#ifdef __SANITIZE_ADDRESS__
    std::string runtime;
    run_command("gcc -print-file-name=libasan.so", &runtime);
    runtime.erase(runtime.find_last_not_of(" \n") + 1);
    // libstdc++ too, so that the runtime can intercept C++ throws (the hosts are C).
    return "ASAN_OPTIONS=detect_leaks=0 LD_PRELOAD=\"" + runtime + " libstdc++.so.6\" ";
#else
    return "";
#endif
}

std::string read_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

int run_command(const std::string& command, std::string* output) {
    std::string full = command + " 2>&1";
    FILE* pipe = popen(full.c_str(), "r");
    if (!pipe) return -1;
    std::array<char, 4096> buf;
    std::size_t n;
    while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0)
        if (output) output->append(buf.data(), n);
    int status = pclose(pipe);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace posesketch::testing
