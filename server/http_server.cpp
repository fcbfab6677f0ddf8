#include "http_server.h"

#include <cstdio>
#include <regex>
#include <stdexcept>

#include <httplib.h>

#include "page_assets.h"

namespace posesketch {

namespace {

using nlohmann::json;

constexpr const char* kJson = "application/json; charset=utf-8";
constexpr const char* kContentSecurityPolicy =
    "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self'; connect-src 'self'; "
    "font-src 'self'; object-src 'none'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

void send_json(httplib::Response& res, const json& body, int status = 200) {
    res.status = status;
    // Messages may quote what a user sent: bytes that are not UTF-8 are replaced, never a failure.
    res.set_content(body.dump(-1, ' ', false, json::error_handler_t::replace), kJson);
    res.set_header("Cache-Control", "no-store");
}

void send_error(httplib::Response& res, int status, const std::string& message) {
    send_json(res, json{{"error", message}, {"status", status}}, status);
}

bool loopback_name(const std::string& host) {
    return host == "localhost" || host == "::1" || host == "[::1]" || host.rfind("127.", 0) == 0 ||
           (host.size() > 10 && host.compare(host.size() - 10, 10, ".localhost") == 0);
}

// The host of a Host header, without its port.
std::string host_name(const std::string& header) {
    if (!header.empty() && header.front() == '[') return header.substr(0, header.find(']') + 1);
    return header.substr(0, header.find(':'));
}

// The routes, for telling an unknown path (404) from a method a known path
// does not take (405) before anything is read.
struct Route {
    std::regex pattern;
    const char* methods;  // as in an Allow header
};

const std::vector<Route>& api_routes() {
    static const std::vector<Route> routes = {
        {std::regex("/api/info"), "GET, HEAD"},
        {std::regex("/api/search"), "POST"},
        {std::regex("/api/sequence"), "POST"},
        {std::regex("/api/clips/[0-9]+"), "GET, HEAD"},
        {std::regex("/api/clips/[0-9]+/(pose|poses|bvh|motion\\.svg)"), "GET, HEAD"},
    };
    return routes;
}

const char* allowed_methods(const std::string& path) {
    if (path == "/" || find_page_asset(path)) return "GET, HEAD";
    for (const Route& r : api_routes())
        if (std::regex_match(path, r.pattern)) return r.methods;
    return nullptr;
}

bool method_allowed(const char* allowed, const std::string& method) {
    const std::string list = std::string(", ") + allowed + ",";
    return list.find(" " + method + ",") != std::string::npos;
}

const char* status_message(int status) {
    switch (status) {
        case 400: return "bad request";
        case 404: return "not found";
        case 405: return "method not allowed";
        case 413: return "the request body is larger than the server takes";
        case 414: return "the request's address is too long";
        case 431: return "the request's headers are too large";
        default: return "the request could not be answered";
    }
}

template <typename Handler>
void answer(httplib::Response& res, Handler&& handler) {
    try {
        handler();
    } catch (const ApiError& e) {
        send_error(res, e.status(), e.what());
    }
    // Anything else reaches the exception handler: a 500 that names it.
}

}  // namespace

HttpServer::HttpServer(Api& api, const ServeOptions& options)
    : api_(api), options_(options), server_(std::make_unique<httplib::Server>()) {
    httplib::Server& s = *server_;
    const int threads = options_.threads;
    s.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<std::size_t>(threads)); };
    s.set_payload_max_length(kMostBodyBytes);
    // Headers and body leave in separate writes: with Nagle's algorithm the
    // body would wait for the client's delayed ACK (measured: 20 ms of a 21
    // ms search on loopback).
    s.set_tcp_nodelay(true);
    // An idle keep-alive connection holds a worker thread: short, so that
    // neither shutting down nor other clients wait long for it.
    s.set_keep_alive_timeout(2);
    s.set_read_timeout(10);
    s.set_write_timeout(10);
    s.set_default_headers({
        {"Content-Security-Policy", kContentSecurityPolicy},
        {"X-Content-Type-Options", "nosniff"},
        {"X-Frame-Options", "DENY"},
        {"Referrer-Policy", "no-referrer"},
        {"Cross-Origin-Opener-Policy", "same-origin"},
        {"Cross-Origin-Resource-Policy", "same-origin"},
        {"Permissions-Policy", "camera=(), microphone=(), geolocation=()"},
    });
    add_routes();
}

HttpServer::~HttpServer() = default;

void HttpServer::add_routes() {
    httplib::Server& s = *server_;
    const bool loopback_only = loopback_name(options_.host);

    s.set_pre_routing_handler([loopback_only](const httplib::Request& req, httplib::Response& res) {
        if (loopback_only && req.has_header("Host") && !loopback_name(host_name(req.get_header_value("Host")))) {
            send_error(res, 403,
                       "this server answers requests addressed to this machine only (localhost, 127.0.0.1), not to '" +
                           req.get_header_value("Host") + "'");
            return httplib::Server::HandlerResponse::Handled;
        }
        const char* allowed = allowed_methods(req.path);
        if (!allowed) {
            send_error(res, 404,
                       req.path.rfind("/api/", 0) == 0
                           ? "no API path " + req.path +
                                 "; the API is GET /api/info, POST /api/search, POST /api/sequence, GET /api/clips/ID, "
                                 "GET /api/clips/ID/pose, GET /api/clips/ID/poses, GET /api/clips/ID/bvh, "
                                 "GET /api/clips/ID/motion.svg"
                           : "no page " + req.path + " here; the sketch page is at /");
            return httplib::Server::HandlerResponse::Handled;
        }
        if (!method_allowed(allowed, req.method)) {
            send_error(res, 405, req.method + " is not for " + req.path + "; it takes " + allowed);
            res.set_header("Allow", allowed);
            return httplib::Server::HandlerResponse::Handled;
        }
        return httplib::Server::HandlerResponse::Unhandled;
    });

    const auto asset = [](const std::string& path, httplib::Response& res) {
        const PageAsset* a = find_page_asset(path);
        res.set_content(std::string(a->content), std::string(a->content_type).c_str());
        res.set_header("Cache-Control", "no-cache");
    };
    s.Get("/", [asset](const httplib::Request&, httplib::Response& res) { asset("/index.html", res); });
    for (std::size_t i = 0; i < page_asset_count(); ++i) {
        const std::string path(page_asset(i).path);
        s.Get(path, [asset, path](const httplib::Request&, httplib::Response& res) { asset(path, res); });
    }

    s.Get("/api/info", [this](const httplib::Request&, httplib::Response& res) {
        answer(res, [&] { send_json(res, api_.info()); });
    });
    s.Post("/api/search", [this](const httplib::Request& req, httplib::Response& res) {
        answer(res, [&] { send_json(res, api_.search(req.body)); });
    });
    s.Post("/api/sequence", [this](const httplib::Request& req, httplib::Response& res) {
        answer(res, [&] { send_json(res, api_.sequence(req.body)); });
    });
    s.Get(R"(/api/clips/([0-9]+))", [this](const httplib::Request& req, httplib::Response& res) {
        answer(res, [&] { send_json(res, api_.clip(req.matches[1], req.params)); });
    });
    s.Get(R"(/api/clips/([0-9]+)/pose)", [this](const httplib::Request& req, httplib::Response& res) {
        answer(res, [&] { send_json(res, api_.pose(req.matches[1], req.params)); });
    });
    s.Get(R"(/api/clips/([0-9]+)/poses)", [this](const httplib::Request& req, httplib::Response& res) {
        answer(res, [&] { send_json(res, api_.poses(req.matches[1], req.params)); });
    });
    s.Get(R"(/api/clips/([0-9]+)/bvh)", [this](const httplib::Request& req, httplib::Response& res) {
        answer(res, [&] {
            Download d = api_.bvh(req.matches[1], req.params);
            res.set_content(std::move(d.body), "application/octet-stream");
            res.set_header("Content-Disposition", "attachment; filename=\"" + d.filename + "\"");
            res.set_header("Cache-Control", "no-store");
        });
    });

    s.Get(R"(/api/clips/([0-9]+)/motion\.svg)", [this](const httplib::Request& req, httplib::Response& res) {
        answer(res, [&] {
            res.set_content(api_.motion_svg(req.matches[1], req.params), "image/svg+xml");
            res.set_header("Cache-Control", "no-store");
        });
    });

    // Statuses the library sets itself (a body over the limit, a request it
    // cannot parse) get the same JSON as the API's own errors.
    const httplib::Server::HandlerWithResponse on_error = [](const httplib::Request&, httplib::Response& res) {
        if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
        send_error(res, res.status,
                   res.status == 413 ? "the request body is larger than " + std::to_string(kMostBodyBytes) + " bytes"
                                     : status_message(res.status));
        return httplib::Server::HandlerResponse::Handled;
    };
    s.set_error_handler(on_error);
    s.set_exception_handler([](const httplib::Request& req, httplib::Response& res, std::exception_ptr error) {
        std::string what = "unknown error";
        try {
            if (error) std::rethrow_exception(error);
        } catch (const std::exception& e) {
            what = e.what();
        } catch (...) {
        }
        std::fprintf(stderr, "posesketch-serve: %s %s: %s\n", req.method.c_str(), req.path.c_str(), what.c_str());
        send_error(res, 500, "the server failed: " + what);
    });
    if (!options_.quiet)
        s.set_logger([](const httplib::Request& req, const httplib::Response& res) {
            std::fprintf(stderr, "%s %s %d %zu\n", req.method.c_str(), req.path.c_str(), res.status, res.body.size());
        });
}

int HttpServer::bind() {
    httplib::Server& s = *server_;
    int port = options_.port;
    if (port == 0) {
        port = s.bind_to_any_port(options_.host);
        if (port <= 0) throw std::runtime_error("cannot listen on " + options_.host + " (any port)");
    } else if (!s.bind_to_port(options_.host, port)) {
        throw std::runtime_error("cannot listen on " + options_.host + " port " + std::to_string(port) +
                                 " (in use? try --port 0)");
    }
    return port;
}

bool HttpServer::run() { return server_->listen_after_bind(); }

void HttpServer::stop() { server_->stop(); }

}  // namespace posesketch
