// The command line of posesketch-serve.
#pragma once

#include <stdexcept>
#include <string>

namespace posesketch {

struct ServeOptions {
    std::string database;
    std::string host = "127.0.0.1";  // loopback: reachable from this machine only
    int port = 8080;                 // 0: any free port (the URL printed says which)
    int threads = 8;                 // requests served at once, a read-only connection each
    bool quiet = false;              // no line per request on standard error
    bool help = false;
    bool version = false;            // print the version and exit
};

class ServeUsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Throws ServeUsageError naming the argument that cannot be used.
ServeOptions parse_serve_options(int argc, const char* const* argv);
const char* serve_usage();

}  // namespace posesketch
