// posesketch-serve's HTTP side, over cpp-httplib: the page's files, the JSON
// API (api.h) under /api/, the headers every answer carries, and errors as
// JSON with a clear status. The API answers read-only questions only: no
// route writes, and the connections could not if one tried.
//
// Every answer carries a strict Content-Security-Policy (everything from this
// origin, no inline script or style, no frames, no plugins) and headers that
// keep it from being sniffed, framed or cached where it should not be. Bound
// to a loopback address, the server answers only requests addressed to a
// loopback name (the Host header), so that a page elsewhere cannot reach it
// by pointing a name of its own at 127.0.0.1.
#pragma once

#include <memory>
#include <string>

#include "api.h"
#include "serve_options.h"

namespace httplib {
class Server;
}

namespace posesketch {

class HttpServer {
public:
    HttpServer(Api& api, const ServeOptions& options);
    ~HttpServer();

    // Binds the address; returns the port (the one chosen when asked for 0).
    // Throws std::runtime_error when it cannot be bound.
    int bind();
    // Serves until stop(); returns false when listening failed.
    bool run();
    // From any thread: stops accepting, lets the requests in progress end.
    void stop();

private:
    void add_routes();

    Api& api_;
    ServeOptions options_;
    std::unique_ptr<httplib::Server> server_;
};

}  // namespace posesketch
