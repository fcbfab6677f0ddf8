// posesketch-serve: the sketch page and its JSON API over a posesketch
// database, opened read-only. A program of this project over the same
// extension code as posesketch-load: it links the SQLite glue and registers
// the posesketch functions on each of its connections.
//
// SIGINT and SIGTERM are taken by one thread of their own (blocked in every
// other, before any is started), which stops the server; the requests in
// progress finish, the connections close, and the program exits 0.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <exception>
#include <thread>

#include <pthread.h>
#include <sqlite3.h>

#include "api.h"
#include "base/version.h"
#include "connection_pool.h"
#include "database.h"
#include "http_server.h"
#include "serve_options.h"
#include "statement.h"

namespace posesketch {
namespace {

constexpr int kExitFailed = 1;
constexpr int kExitUsage = 2;

std::string url_host(const std::string& host) {
    if (host == "0.0.0.0" || host == "::") return "127.0.0.1";
    return host.find(':') != std::string::npos ? "[" + host + "]" : host;
}

int serve(const ServeOptions& options) {
    sigset_t stop_signals;
    sigemptyset(&stop_signals);
    sigaddset(&stop_signals, SIGINT);
    sigaddset(&stop_signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

    ConnectionPool pool(options.database, options.threads);
    std::int64_t clips = 0, frames = 0;
    {
        auto lease = pool.acquire();
        Statement counts(lease.get(), "SELECT count(*), coalesce(sum(frame_count), 0) FROM clips");
        counts.step();
        clips = counts.column_int64(0);
        frames = counts.column_int64(1);
        counts.reset();
    }
    Api api(pool);
    HttpServer server(api, options);
    const int port = server.bind();
    std::printf("posesketch-serve: %s (%lld clips, %lld frames), read-only\n", options.database.c_str(),
                static_cast<long long>(clips), static_cast<long long>(frames));
    std::printf("posesketch-serve: open http://%s:%d/ (Ctrl-C stops)\n", url_host(options.host).c_str(), port);
    std::fflush(stdout);

    std::atomic<bool> done{false};
    std::thread signals([&] {
        const timespec tick{0, 200 * 1000 * 1000};
        while (!done.load()) {
            const int signal = sigtimedwait(&stop_signals, nullptr, &tick);
            if (signal == SIGINT || signal == SIGTERM) {
                std::printf("posesketch-serve: %s, stopping\n", signal == SIGINT ? "SIGINT" : "SIGTERM");
                std::fflush(stdout);
                server.stop();
                return;
            }
        }
    });
    const bool served = server.run();
    done = true;
    signals.join();
    if (!served) {
        std::fprintf(stderr, "posesketch-serve: listening failed\n");
        return kExitFailed;
    }
    std::printf("posesketch-serve: stopped\n");
    return 0;
}

}  // namespace
}  // namespace posesketch

int main(int argc, char** argv) {
    using namespace posesketch;
    ServeOptions options;
    try {
        options = parse_serve_options(argc, argv);
    } catch (const ServeUsageError& e) {
        std::fprintf(stderr, "posesketch-serve: %s\n%s", e.what(), serve_usage());
        return kExitUsage;
    }
    if (options.help) {
        std::printf("%s", serve_usage());
        return 0;
    }
    if (options.version) {
        std::printf("posesketch-serve %s (SQLite %s)\n", version(), sqlite3_libversion());
        return 0;
    }
    try {
        return serve(options);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "posesketch-serve: %s\n", e.what());
        return kExitFailed;
    }
}
