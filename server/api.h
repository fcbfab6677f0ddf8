// The JSON API of posesketch-serve, apart from HTTP (http_server.h routes
// requests here): search, a clip's details, a frame's pose, a range's poses
// for playback, a range as BVH, and what the database holds. Every answer is
// read through the extension's own code and SQL functions (sketch_search,
// pose_sketch, the figure and export code behind pose_svg and bvh_export) on
// a read-only connection from the pool.
//
// A request that cannot be answered as asked throws ApiError with the HTTP
// status and a message for the user: 400 for a body that is not JSON, a bad
// sketch, an unknown field, option or parameter, a value out of range; 404
// for a clip the database does not have. Anything else that goes wrong is
// the server's fault (500).
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "connection_pool.h"

namespace posesketch {

class ApiError : public std::runtime_error {
public:
    ApiError(int status, const std::string& message) : std::runtime_error(message), status_(status) {}
    int status() const { return status_; }

private:
    int status_;
};

using QueryParams = std::multimap<std::string, std::string>;

// Bounds on what one request may ask for, so that no request can make the
// server hold or send more than a few megabytes.
constexpr std::size_t kMostBodyBytes = 64 * 1024;  // a drawing and its options take about 1 KB
constexpr long kMostResults = 100;                 // results a page
constexpr long kMostOffset = 10000;                // results skipped before a page
constexpr long kMostPoses = 5000;                  // poses of one playback request
constexpr long kMostAround = 1000;                 // frames of context on each side
constexpr long kMostExportFrames = 100000;         // frames of one BVH download

struct Download {
    std::string filename;  // ASCII letters, digits, '-', '_' and '.' only
    std::string body;
};

class Api {
public:
    explicit Api(ConnectionPool& pool) : pool_(pool) {}

    // GET /api/info
    nlohmann::json info();
    // POST /api/search {"sketch": {...}, "options": {...}, "offset": 0, "count": 12}
    nlohmann::json search(const std::string& body);
    // POST /api/sequence {"sketches": [{...}, {...}], "options": {...}, "offset": 0, "count": 12}:
    // sketch_sequence's rows, each with the pose of every best frame
    nlohmann::json sequence(const std::string& body);
    // GET /api/clips/ID
    nlohmann::json clip(const std::string& id, const QueryParams& params);
    // GET /api/clips/ID/pose?frame=N
    nlohmann::json pose(const std::string& id, const QueryParams& params);
    // GET /api/clips/ID/poses?first=A&last=B[&around=N][&step=S][&camera=F]
    nlohmann::json poses(const std::string& id, const QueryParams& params);
    // GET /api/clips/ID/bvh[?first=A&last=B]
    Download bvh(const std::string& id, const QueryParams& params);
    // GET /api/clips/ID/motion.svg?first=A&last=B[&poses=N]: motion_svg's strip
    std::string motion_svg(const std::string& id, const QueryParams& params);

private:
    ConnectionPool& pool_;
};

}  // namespace posesketch
