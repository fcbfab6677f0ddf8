#include "serve_options.h"

#include <charconv>
#include <cstring>
#include <vector>

namespace posesketch {

namespace {

constexpr int kMostThreads = 64;

int parse_number(const std::string& text, const char* flag, int lowest, int highest, const char* what) {
    int n = lowest - 1;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), n);
    if (r.ec != std::errc() || r.ptr != text.data() + text.size() || n < lowest || n > highest)
        throw ServeUsageError(std::string(flag) + ": expected " + what + " from " + std::to_string(lowest) + " to " +
                              std::to_string(highest) + ", got '" + text + "'");
    return n;
}

}  // namespace

const char* serve_usage() {
    return "usage: posesketch-serve DB [--host 127.0.0.1] [--port 8080] [--threads 8] [--quiet]\n"
           "Serves the sketch page and its JSON API over the posesketch database DB,\n"
           "opened read-only: pose a stick figure in a browser and watch the motions\n"
           "that match come up. Stops on Ctrl-C (SIGINT) or SIGTERM.\n"
           "  --host ADDRESS   the address to listen on (default 127.0.0.1, this machine\n"
           "                   only; 0.0.0.0 opens it to the network)\n"
           "  --port N         the port (default 8080; 0 picks a free one)\n"
           "  --threads N      requests served at once (default 8), each on a connection\n"
           "                   of its own; all share one index in memory\n"
           "  --quiet          no line per request on standard error\n"
           "  --version        print the version of posesketch and of SQLite, and exit\n";
}

ServeOptions parse_serve_options(int argc, const char* const* argv) {
    ServeOptions options;
    std::vector<std::string> positional;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        const auto value = [&]() -> std::string {
            if (i + 1 >= argc) throw ServeUsageError(arg + " needs a value");
            return argv[++i];
        };
        if (arg == "--help" || arg == "-h") options.help = true;
        else if (arg == "--host") options.host = value();
        else if (arg == "--port") options.port = parse_number(value(), "--port", 0, 65535, "a port");
        else if (arg == "--threads") options.threads = parse_number(value(), "--threads", 1, kMostThreads, "a number of threads");
        else if (arg == "--quiet") options.quiet = true;
        else if (arg == "--version") options.version = true;
        else if (!arg.empty() && arg[0] == '-') throw ServeUsageError("unknown option " + arg);
        else positional.push_back(arg);
    }
    if (options.help || options.version) return options;
    if (positional.size() != 1)
        throw ServeUsageError(positional.empty() ? "no database given" : "one database only, got " +
                                                                             std::to_string(positional.size()) + " paths");
    options.database = positional[0];
    if (options.host.empty()) throw ServeUsageError("--host: expected an address, got ''");
    return options;
}

}  // namespace posesketch
