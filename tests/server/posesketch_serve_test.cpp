// posesketch-serve as a user runs it: the real program on the demo
// database, a real HTTP client (cpp-httplib's). The API's answers against
// the SQL functions they come from (sketch_search, pose_sketch, bvh_export)
// run on the same file; every kind of bad request a clear status with a
// JSON message; the page and its headers; the file never written; one
// index for every worker; SIGINT and SIGTERM stop it cleanly.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "base/sha256.h"
#include "base/version.h"
#include "demo_database.h"
#include "sql_connection.h"
#include "test_data.h"

namespace posesketch {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::SqlConnection;

fs::path serve_path() { return testing::build_dir() / "posesketch-serve"; }

// The program, started with its standard output read until it prints its
// URL; stopped with a signal, its exit status kept.
class ServerProcess {
public:
    explicit ServerProcess(const std::vector<std::string>& args) {
        int out[2];
        if (pipe(out) != 0) throw std::runtime_error("pipe");
        pid_ = fork();
        // -1 must never reach kill(): kill(-1, ...) signals every process the user may signal.
        if (pid_ < 0) throw std::runtime_error("fork");
        if (pid_ == 0) {
            dup2(out[1], STDOUT_FILENO);
            close(out[0]);
            close(out[1]);
            std::vector<char*> argv;
            std::string program = serve_path().string();
            argv.push_back(program.data());
            std::vector<std::string> copy = args;
            for (auto& a : copy) argv.push_back(a.data());
            argv.push_back(nullptr);
            execv(argv[0], argv.data());
            _exit(127);
        }
        close(out[1]);
        output_ = fdopen(out[0], "r");
        char line[4096];
        while (std::fgets(line, sizeof line, output_)) {
            printed_ += line;
            std::smatch m;
            const std::string text = line;
            if (std::regex_search(text, m, std::regex("open http://([^:/]+):([0-9]+)/"))) {
                host_ = m[1];
                port_ = std::stoi(m[2]);
                break;
            }
        }
    }

    ~ServerProcess() {
        if (pid_ > 0 && !stopped_) stop(SIGTERM);
        if (output_) std::fclose(output_);
    }

    int port() const { return port_; }
    const std::string& host() const { return host_; }
    const std::string& printed() const { return printed_; }

    // Sends the signal, waits (at most 10 s) and returns the exit status,
    // -1 if it had to be killed or died of a signal.
    int stop(int signal) {
        stopped_ = true;
        if (pid_ <= 0) return -1;
        kill(pid_, signal);
        for (int i = 0; i < 1000; ++i) {
            int status = 0;
            if (waitpid(pid_, &status, WNOHANG) == pid_) {
                char line[4096];
                while (std::fgets(line, sizeof line, output_)) printed_ += line;
                return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        kill(pid_, SIGKILL);
        waitpid(pid_, nullptr, 0);
        return -1;
    }

private:
    pid_t pid_ = -1;
    FILE* output_ = nullptr;
    std::string printed_, host_;
    int port_ = 0;
    bool stopped_ = false;
};

json body_of(const httplib::Result& r) {
    if (!r) return json();
    try {
        return json::parse(r->body);
    } catch (const json::exception&) {
        return json();
    }
}

std::string t_pose() {
    return R"({"head":[0,175], "neck":[0,150], "pelvis":[0,100],
        "left_shoulder":[15,145], "left_elbow":[45,145], "left_wrist":[75,145],
        "right_shoulder":[-15,145], "right_elbow":[-45,145], "right_wrist":[-75,145],
        "left_hip":[10,95], "left_knee":[11,52], "left_ankle":[12,8],
        "right_hip":[-10,95], "right_knee":[-11,52], "right_ankle":[-12,8]})";
}

class ServeTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = new fs::path(testing::fresh_temp_dir("s-serve"));
        db_ = new fs::path(testing::make_demo_database(*dir_));
        digest_before_ = new std::string(file_digest());
        server_ = new ServerProcess({db_->string(), "--port", "0", "--quiet"});
    }
    static void TearDownTestSuite() {
        const int status = server_->stop(SIGTERM);
        EXPECT_EQ(status, 0) << server_->printed();
        EXPECT_NE(server_->printed().find("stopped"), std::string::npos) << server_->printed();
        // Nothing any request did wrote to the database.
        EXPECT_EQ(file_digest(), *digest_before_);
        delete server_;
        fs::remove_all(*dir_);
        delete digest_before_;
        delete db_;
        delete dir_;
    }

    static std::string file_digest() {
        Sha256 sha;
        const std::string bytes = testing::read_file(*db_);
        sha.update(bytes.data(), bytes.size());
        return sha.hex_digest();
    }

    httplib::Client client() const {
        httplib::Client c("127.0.0.1", server_->port());
        c.set_read_timeout(10);
        return c;
    }
    httplib::Result search(const json& request) const {
        return client().Post("/api/search", request.dump(), "application/json");
    }

    static fs::path* dir_;
    static fs::path* db_;
    static std::string* digest_before_;
    static ServerProcess* server_;
};

fs::path* ServeTest::dir_ = nullptr;
fs::path* ServeTest::db_ = nullptr;
std::string* ServeTest::digest_before_ = nullptr;
ServerProcess* ServeTest::server_ = nullptr;

TEST_F(ServeTest, PrintsWhereItServesAndWhat) {
    ASSERT_GT(server_->port(), 0) << server_->printed();
    EXPECT_EQ(server_->host(), "127.0.0.1");
    EXPECT_NE(server_->printed().find("(8 clips, "), std::string::npos) << server_->printed();
    EXPECT_NE(server_->printed().find("read-only"), std::string::npos);
}

TEST_F(ServeTest, ThePageAndItsFilesWithAStrictContentSecurityPolicy) {
    auto page = client().Get("/");
    ASSERT_TRUE(page);
    EXPECT_EQ(page->status, 200);
    EXPECT_EQ(page->get_header_value("Content-Type"), "text/html; charset=utf-8");
    const std::string csp = page->get_header_value("Content-Security-Policy");
    EXPECT_NE(csp.find("default-src 'self'"), std::string::npos) << csp;
    EXPECT_NE(csp.find("script-src 'self'"), std::string::npos) << csp;
    EXPECT_NE(csp.find("style-src 'self'"), std::string::npos) << csp;
    EXPECT_NE(csp.find("frame-ancestors 'none'"), std::string::npos) << csp;
    EXPECT_EQ(csp.find("unsafe"), std::string::npos) << csp;
    EXPECT_EQ(page->get_header_value("X-Content-Type-Options"), "nosniff");
    EXPECT_EQ(page->get_header_value("X-Frame-Options"), "DENY");
    // No inline script or style for the policy to refuse: every one comes from a file.
    EXPECT_EQ(page->body.find("<style"), std::string::npos);
    EXPECT_EQ(page->body.find(" style="), std::string::npos);
    EXPECT_EQ(std::regex_search(page->body, std::regex("<script(?![^>]*\\ssrc=)")), false);
    // Every file the page names is served, with its type.
    const std::regex reference("(?:src|href)=\"(/[a-z_.]+)\"");
    int files = 0;
    for (std::sregex_iterator it(page->body.begin(), page->body.end(), reference), end; it != end; ++it) {
        auto file = client().Get((*it)[1].str());
        ASSERT_TRUE(file);
        EXPECT_EQ(file->status, 200) << (*it)[1];
        EXPECT_FALSE(file->body.empty()) << (*it)[1];
        ++files;
    }
    EXPECT_GE(files, 3);
    auto script = client().Get("/app.js");
    ASSERT_TRUE(script);
    EXPECT_EQ(script->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
    EXPECT_EQ(client().Get("/figure.js")->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
    EXPECT_EQ(client().Get("/style.css")->get_header_value("Content-Type"), "text/css; charset=utf-8");
    EXPECT_EQ(script->body, testing::read_file(testing::source_dir() / "server/page/app.js"));
}

TEST_F(ServeTest, InfoTellsWhatTheDatabaseHolds) {
    SqlConnection sql(*db_, true);
    const json info = body_of(client().Get("/api/info"));
    EXPECT_EQ(info.at("clips").get<long>(), 8);
    EXPECT_EQ(std::to_string(info.at("frames").get<long>()), sql.value("SELECT sum(frame_count) FROM clips"));
    EXPECT_EQ(info.at("index_config").dump(), json::parse(sql.value("SELECT posesketch_index_config()")).dump());
    EXPECT_EQ(info.at("limits").at("count").get<long>(), 100);
}

TEST_F(ServeTest, SearchAnswersWhatSketchSearchAnswers) {
    SqlConnection sql(*db_, true);
    for (const std::string options : {"{}", R"({"rank": "paper"})", R"({"min_frames": 3, "tolerance_deg": 15})"}) {
        SCOPED_TRACE(options);
        const auto r = search({{"sketch", json::parse(t_pose())}, {"options", json::parse(options)}, {"count", 6}});
        ASSERT_TRUE(r);
        ASSERT_EQ(r->status, 200) << r->body;
        EXPECT_EQ(r->get_header_value("Content-Type"), "application/json; charset=utf-8");
        EXPECT_EQ(r->get_header_value("Cache-Control"), "no-store");
        const json answer = json::parse(r->body);
        json with_limit = json::parse(options);
        with_limit["limit"] = 6;
        const auto rows = sql.rows(
            "SELECT s.rank, s.clip_id, c.name, s.start_frame, s.end_frame, s.matched_parts, s.parts, s.score, "
            "s.best_frame, pose_sketch(s.clip_id, s.best_frame) FROM sketch_search(?, ?) AS s "
            "JOIN clips AS c USING (clip_id) ORDER BY s.rank",
            {t_pose(), with_limit.dump()});
        const json& results = answer.at("results");
        ASSERT_EQ(results.size(), rows.size());
        ASSERT_EQ(rows.size(), 6u);
        for (std::size_t i = 0; i < rows.size(); ++i) {
            const json& got = results[i];
            EXPECT_EQ(std::to_string(got.at("rank").get<long>()), *rows[i][0]);
            EXPECT_EQ(std::to_string(got.at("clip_id").get<long>()), *rows[i][1]);
            EXPECT_EQ(got.at("clip").get<std::string>(), *rows[i][2]);
            EXPECT_EQ(std::to_string(got.at("start_frame").get<long>()), *rows[i][3]);
            EXPECT_EQ(std::to_string(got.at("end_frame").get<long>()), *rows[i][4]);
            EXPECT_EQ(std::to_string(got.at("matched_parts").get<long>()), *rows[i][5]);
            std::string parts;
            for (const auto& p : got.at("parts")) parts += (parts.empty() ? "" : ",") + p.get<std::string>();
            EXPECT_EQ(parts, *rows[i][6]);
            EXPECT_NEAR(got.at("score").get<double>(), std::stod(*rows[i][7]), 1e-9);
            EXPECT_EQ(std::to_string(got.at("best_frame").get<long>()), *rows[i][8]);
            // The picture's joints are pose_sketch's, number for number.
            EXPECT_EQ(got.at("pose"), json::parse(*rows[i][9]));
            EXPECT_EQ(got.at("depth").size(), 15u);
        }
        EXPECT_TRUE(answer.at("more").get<bool>());
    }
}

TEST_F(ServeTest, PagesFollowOneAnother) {
    const json all = body_of(search({{"sketch", json::parse(t_pose())}, {"count", 9}}));
    ASSERT_EQ(all.at("results").size(), 9u);
    json paged = json::array();
    for (int offset : {0, 3, 6}) {
        const json page = body_of(search({{"sketch", json::parse(t_pose())}, {"offset", offset}, {"count", 3}}));
        EXPECT_EQ(page.at("offset").get<int>(), offset);
        for (const auto& r : page.at("results")) paged.push_back(r);
    }
    EXPECT_EQ(paged, all.at("results"));
    // The last page says so.
    const json last = body_of(search({{"sketch", json::parse(t_pose())}, {"offset", 10000}, {"count", 5}}));
    EXPECT_TRUE(last.at("results").empty());
    EXPECT_FALSE(last.at("more").get<bool>());
    // The sketch may come as text, as sketch_search takes it.
    const json as_text = body_of(search({{"sketch", t_pose()}, {"count", 9}}));
    EXPECT_EQ(as_text.at("results"), all.at("results"));
}

struct BadRequest {
    const char* what;
    std::string body;
    int status;
    const char* message;  // a part of the error message
};

TEST_F(ServeTest, BadSearchesGetAStatusAndAMessage) {
    const std::string sketch = t_pose();
    const std::vector<BadRequest> cases = {
        {"not JSON", "{\"sketch\": ", 400, "the body is not valid JSON: parse error at line 1, column 12"},
        {"not an object", "[1, 2]", 400, "the body must be a JSON object, got array"},
        {"empty", "", 400, "the request has no body"},
        {"no sketch", R"({"count": 3})", 400, "the body has no sketch"},
        {"unknown field", R"({"sketch": {}, "ofset": 3})", 400, "unknown field 'ofset'"},
        {"sketch of numbers", R"({"sketch": 12})", 400, "sketch must be a JSON object of joints"},
        {"unknown joint", R"({"sketch": {"hed": [0, 1]}})", 400, "unknown joint name 'hed' in sketch"},
        {"nothing drawn", R"({"sketch": {"head": [0, 1]}})", 400, "sketch has nothing to match"},
        {"unknown option", "{\"sketch\": " + sketch + ", \"options\": {\"limt\": 3}}", 400,
         "unknown search option 'limt'"},
        {"bad option", "{\"sketch\": " + sketch + ", \"options\": {\"rank\": \"best\"}}", 400, "rank"},
        {"limit", "{\"sketch\": " + sketch + ", \"options\": {\"limit\": 3}}", 400, "ask with offset and count"},
        {"count too large", "{\"sketch\": " + sketch + ", \"count\": 101}", 400, "count must be from 1 to 100, got 101"},
        {"offset not a number", "{\"sketch\": " + sketch + ", \"offset\": \"2\"}", 400, "offset must be a whole number"},
        {"nested", std::string(5000, '[') + std::string(5000, ']'), 400, "nest deeper than 16 levels"},
        {"not UTF-8", "{\"sketch\": \"\xff\xfe\"}", 400, "not valid JSON"},
        {"too large", "{\"sketch\": \"" + std::string(70000, ' ') + "\"}", 413, "larger than 65536 bytes"},
    };
    for (const BadRequest& c : cases) {
        SCOPED_TRACE(c.what);
        const auto r = client().Post("/api/search", c.body, "application/json");
        ASSERT_TRUE(r);
        EXPECT_EQ(r->status, c.status) << r->body;
        EXPECT_EQ(r->get_header_value("Content-Type"), "application/json; charset=utf-8");
        const json error = body_of(r);
        ASSERT_TRUE(error.is_object()) << r->body;
        EXPECT_NE(error.value("error", "").find(c.message), std::string::npos) << r->body;
        EXPECT_EQ(error.value("status", 0), c.status);
        EXPECT_FALSE(r->get_header_value("Content-Security-Policy").empty());
    }
    // It is still up and answering.
    EXPECT_EQ(search({{"sketch", json::parse(sketch)}})->status, 200);
}

// Arms out, then up: sketch_sequence's rows with each pose drawn.
TEST_F(ServeTest, SequenceAnswersWhatSketchSequenceAnswers) {
    SqlConnection sql(*db_, true);
    json arms_up = json::parse(t_pose());
    for (const char* side : {"right", "left"}) {
        const double x = std::string(side) == "right" ? -1.0 : 1.0;
        const auto shoulder = arms_up.at(std::string(side) + "_shoulder");
        arms_up[std::string(side) + "_elbow"] = {shoulder[0].get<double>() + 0.1 * x, shoulder[1].get<double>() + 1.0};
        arms_up[std::string(side) + "_wrist"] = {shoulder[0].get<double>() + 0.2 * x, shoulder[1].get<double>() + 2.0};
    }
    const json sketches = json::array({json::parse(t_pose()), arms_up});
    const auto r = client().Post("/api/sequence",
                                 json({{"sketches", sketches}, {"options", {{"max_gap_s", 1.5}}}, {"count", 4}}).dump(),
                                 "application/json");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    const json answer = json::parse(r->body);
    const auto rows = sql.rows(
        "SELECT s.rank, c.name, s.start_frame, s.end_frame, s.frames, s.score, s.matched_parts FROM "
        "sketch_sequence(?, '{\"max_gap_s\": 1.5, \"limit\": 4}') AS s JOIN clips AS c USING (clip_id) ORDER BY s.rank",
        {sketches.dump()});
    const json& results = answer.at("results");
    ASSERT_FALSE(rows.empty());
    ASSERT_EQ(results.size(), rows.size());
    EXPECT_EQ(results[0].at("clip").get<std::string>(), "arms_raised");
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const json& got = results[i];
        EXPECT_EQ(std::to_string(got.at("rank").get<long>()), *rows[i][0]);
        EXPECT_EQ(got.at("clip").get<std::string>(), *rows[i][1]);
        EXPECT_EQ(std::to_string(got.at("start_frame").get<long>()), *rows[i][2]);
        EXPECT_EQ(std::to_string(got.at("end_frame").get<long>()), *rows[i][3]);
        EXPECT_EQ(got.at("frames"), json::parse(*rows[i][4]));
        EXPECT_NEAR(got.at("score").get<double>(), std::stod(*rows[i][5]), 1e-9);
        EXPECT_EQ(std::to_string(got.at("matched_parts").get<long>()), *rows[i][6]);
        ASSERT_EQ(got.at("poses").size(), 2u);
        for (std::size_t p = 0; p < 2; ++p)
            EXPECT_EQ(got.at("poses")[p],
                      json::parse(sql.value("SELECT pose_sketch(?, ?)", {std::to_string(got.at("clip_id").get<long>()),
                                                                        std::to_string(got.at("frames")[p].get<long>())})));
    }
    EXPECT_EQ(answer.at("options"), json({{"max_gap_s", 1.5}}));
    // Mistakes are a 400 with sketch_sequence's own words.
    const std::vector<BadRequest> cases = {
        {"one drawing", json({{"sketches", json::array({arms_up})}}).dump(), 400,
         "sketches must be a JSON array of 2 to 8 drawings, got an array of 1"},
        {"bad second drawing", json({{"sketches", json::array({arms_up, {{"hed", {0, 1}}}})}}).dump(), 400,
         "drawing 2 of 2: unknown joint name 'hed'"},
        {"an object", json({{"sketches", arms_up}}).dump(), 400, "sketches must be a JSON array of 2 to 8 drawings"},
        {"no sketches", R"({"sketch": {}})", 400, "unknown field 'sketch'; the fields are sketches, options"},
        {"bad gap", json({{"sketches", sketches}, {"options", {{"max_gap_s", -1}}}}).dump(), 400,
         "'max_gap_s' must be a number of seconds in [0, 60]"},
    };
    for (const BadRequest& c : cases) {
        SCOPED_TRACE(c.what);
        const auto bad = client().Post("/api/sequence", c.body, "application/json");
        ASSERT_TRUE(bad);
        EXPECT_EQ(bad->status, c.status) << bad->body;
        EXPECT_NE(body_of(bad).value("error", "").find(c.message), std::string::npos) << bad->body;
    }
}

TEST_F(ServeTest, GarbledBodiesAreRefusedWithoutHarm) {
    // Valid requests cut short or with bytes changed, and random bytes: each
    // answered 200 or 400 with a JSON message, never a failure of the server.
    std::mt19937 rng(20261217);
    const std::string valid = json{{"sketch", json::parse(t_pose())}, {"options", {{"rank", "paper"}}}, {"count", 4}}.dump();
    auto c = client();
    int answered = 0;
    for (int i = 0; i < 300; ++i) {
        std::string body = valid;
        if (i % 3 == 0) body.resize(rng() % body.size());
        else if (i % 3 == 1)
            for (int k = 0; k < 3; ++k) body[rng() % body.size()] = static_cast<char>(rng() % 256);
        else {
            body.assign(1 + rng() % 200, ' ');
            for (char& ch : body) ch = static_cast<char>(rng() % 256);
        }
        const auto r = c.Post("/api/search", body, "application/json");
        ASSERT_TRUE(r) << "no answer to body " << i;
        EXPECT_TRUE(r->status == 200 || r->status == 400) << r->status << " " << r->body;
        EXPECT_TRUE(body_of(r).is_object()) << r->body;
        ++answered;
    }
    EXPECT_EQ(answered, 300);
    EXPECT_EQ(search(json::parse(valid))->status, 200);
}

TEST_F(ServeTest, UnknownPathsMethodsAndHostsAreRefused) {
    struct Case {
        const char* method;
        const char* path;
        int status;
        const char* message;
    };
    for (const Case& c : std::vector<Case>{
             {"GET", "/nothing-here", 404, "no page /nothing-here"},
             {"GET", "/api/nothing", 404, "no API path /api/nothing; the API is"},
             {"GET", "/api/search", 405, "GET is not for /api/search; it takes POST"},
             {"DELETE", "/api/clips/1", 405, "DELETE is not for /api/clips/1"},
             {"POST", "/api/clips/1/bvh", 405, "it takes GET, HEAD"},
             {"GET", "/api/clips/1/walk", 404, "no API path"},
         }) {
        SCOPED_TRACE(std::string(c.method) + " " + c.path);
        httplib::Request request;
        request.method = c.method;
        request.path = c.path;
        const auto r = client().send(request);
        ASSERT_TRUE(r);
        EXPECT_EQ(r->status, c.status);
        EXPECT_NE(body_of(r).value("error", "").find(c.message), std::string::npos) << r->body;
        if (c.status == 405) {
            EXPECT_FALSE(r->get_header_value("Allow").empty());
        }
    }
    // A name pointed at 127.0.0.1 by someone else's page is not this server's.
    auto c = client();
    const auto r = c.Get("/api/info", httplib::Headers{{"Host", "attacker.example:8080"}});
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 403);
    EXPECT_EQ(c.Get("/api/info", httplib::Headers{{"Host", "localhost:8080"}})->status, 200);
}

TEST_F(ServeTest, ClipDetails) {
    SqlConnection sql(*db_, true);
    const json clip = body_of(client().Get("/api/clips/2"));
    EXPECT_EQ(clip.at("name").get<std::string>(), sql.value("SELECT name FROM clips WHERE clip_id = 2"));
    EXPECT_EQ(std::to_string(clip.at("frame_count").get<long>()), sql.value("SELECT frame_count FROM clips WHERE clip_id = 2"));
    EXPECT_EQ(clip.at("source_path").get<std::string>(), sql.value("SELECT source_path FROM clips WHERE clip_id = 2"));
    EXPECT_TRUE(clip.at("skeleton").at("indexed").get<bool>());
    EXPECT_EQ(clip.at("skeleton").at("roles").size(), 15u);
    EXPECT_EQ(clip.at("skeleton").at("up_axis").get<std::string>(), "y");

    auto missing = client().Get("/api/clips/999");
    EXPECT_EQ(missing->status, 404);
    EXPECT_EQ(body_of(missing).value("error", ""), "no clip 999 in this database");
    EXPECT_EQ(client().Get("/api/clips/99999999999999999999999")->status, 404);
    auto extra = client().Get("/api/clips/2?verbose=1");
    EXPECT_EQ(extra->status, 400);
    EXPECT_EQ(body_of(extra).value("error", ""), "unknown parameter 'verbose' (this request takes none)");
}

TEST_F(ServeTest, AFramesPoseIsPoseSketch) {
    SqlConnection sql(*db_, true);
    const json pose = body_of(client().Get("/api/clips/3/pose?frame=17"));
    EXPECT_EQ(pose.at("joints"), json::parse(sql.value("SELECT pose_sketch(3, 17)")));
    const std::string last = sql.value("SELECT frame_count - 1 FROM clips WHERE clip_id = 3");
    EXPECT_EQ(client().Get("/api/clips/3/pose?frame=" + last)->status, 200);
    for (const auto& [query, message] : std::vector<std::pair<std::string, std::string>>{
             {"", "the frame is missing"},
             {"?frame=" + std::to_string(std::stol(last) + 1), "is outside clip 3"},
             {"?frame=x", "frame must be a whole number, got 'x'"},
             {"?frame=-1", "frame must be from 0 to"},
             {"?frame=1&frame=2", "parameter 'frame' is given more than once"},
             {"?frame=1&fame=2", "unknown parameter 'fame'; the parameters are frame"},
         }) {
        SCOPED_TRACE(query);
        const auto r = client().Get("/api/clips/3/pose" + query);
        EXPECT_EQ(r->status, 400);
        EXPECT_NE(body_of(r).value("error", "").find(message), std::string::npos) << r->body;
    }
    EXPECT_EQ(client().Get("/api/clips/77/pose?frame=1")->status, 404);
}

TEST_F(ServeTest, ARangesPosesForPlayback) {
    SqlConnection sql(*db_, true);
    const long frames = std::stol(sql.value("SELECT frame_count FROM clips WHERE clip_id = 4"));
    const json p = body_of(client().Get("/api/clips/4/poses?first=10&last=20&around=15&camera=12"));
    EXPECT_EQ(p.at("first").get<long>(), 0);  // 10 - 15, clamped to the clip
    EXPECT_EQ(p.at("last").get<long>(), std::min(35L, frames - 1));
    EXPECT_EQ(p.at("range").at("first").get<long>(), 10);
    EXPECT_EQ(p.at("range").at("last").get<long>(), 20);
    const auto& poses = p.at("poses");
    ASSERT_EQ(poses.size(), p.at("frames").size());
    ASSERT_EQ(static_cast<long>(poses.size()), p.at("last").get<long>() + 1);
    ASSERT_EQ(p.at("joints").size(), 15u);
    for (const auto& pose : poses) EXPECT_EQ(pose.size(), 45u);
    // At the camera's own frame the picture plane is that frame's frontal
    // plane, the pelvis at the origin: exactly pose_sketch's drawing, to the
    // 0.001 the poses are rounded to.
    const json drawn = json::parse(sql.value("SELECT pose_sketch(4, 12)"));
    const auto& at_camera = poses[12];
    for (std::size_t j = 0; j < 15; ++j) {
        const std::string role = p.at("joints")[j];
        EXPECT_NEAR(at_camera[3 * j].get<double>(), drawn.at(role)[0].get<double>(), 6e-4) << role;
        EXPECT_NEAR(at_camera[3 * j + 1].get<double>(), drawn.at(role)[1].get<double>(), 6e-4) << role;
    }
    const json stepped = body_of(client().Get("/api/clips/4/poses?first=0&last=30&step=10"));
    EXPECT_EQ(stepped.at("frames"), json::parse("[0, 10, 20, 30]"));
    for (const auto& [query, message] : std::vector<std::pair<std::string, std::string>>{
             {"?first=5", "first and last are needed"},
             {"?first=9&last=3", "first frame 9 is after last frame 3"},
             {"?first=0&last=" + std::to_string(frames), "is outside clip 4"},
             {"?first=0&last=3&around=1001", "around must be from 0 to 1000"},
             {"?first=0&last=3&camera=" + std::to_string(frames), "is outside clip 4"},
             {"?first=0&last=3&step=0", "step must be from 1"},
         }) {
        SCOPED_TRACE(query);
        const auto r = client().Get("/api/clips/4/poses" + query);
        EXPECT_EQ(r->status, 400);
        EXPECT_NE(body_of(r).value("error", "").find(message), std::string::npos) << r->body;
    }
}

TEST_F(ServeTest, ARangeDownloadsAsBvhThatImports) {
    SqlConnection sql(*db_, true);
    const std::string name = sql.value("SELECT name FROM clips WHERE clip_id = 5");
    const auto r = client().Get("/api/clips/5/bvh?first=10&last=30");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    EXPECT_EQ(r->get_header_value("Content-Disposition"), "attachment; filename=\"" + name + "_10-30.bvh\"");
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/octet-stream");
    EXPECT_EQ(r->body, sql.value("SELECT bvh_export(5, 10, 30)"));
    const fs::path file = *dir_ / "download.bvh";
    std::ofstream(file, std::ios::binary) << r->body;
    SqlConnection again(*dir_ / "again.db");
    const std::string clip = again.value("SELECT bvh_import(?)", {file.string()});
    EXPECT_EQ(again.value("SELECT frame_count FROM clips WHERE clip_id = ?", {clip}), "21");

    const auto whole = client().Get("/api/clips/5/bvh");
    EXPECT_EQ(whole->body, sql.value("SELECT bvh_export(5)"));
    EXPECT_EQ(whole->get_header_value("Content-Disposition"), "attachment; filename=\"" + name + ".bvh\"");
    EXPECT_EQ(client().Get("/api/clips/5/bvh?first=3")->status, 400);
    EXPECT_EQ(client().Get("/api/clips/5/bvh?first=3&last=99999")->status, 400);
    EXPECT_EQ(client().Get("/api/clips/55/bvh")->status, 404);
}

TEST_F(ServeTest, ARangeAsAStripOfPosesIsMotionSvg) {
    SqlConnection sql(*db_, true);
    const auto r = client().Get("/api/clips/3/motion.svg?first=10&last=40&poses=4");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    EXPECT_EQ(r->get_header_value("Content-Type"), "image/svg+xml");
    EXPECT_EQ(r->body, sql.value("SELECT motion_svg(3, 10, 40, '{\"poses\": 4, \"size\": 160}')"));
    EXPECT_EQ(client().Get("/api/clips/3/motion.svg?first=10")->status, 400);
    EXPECT_EQ(client().Get("/api/clips/3/motion.svg?first=10&last=40&poses=13")->status, 400);
    EXPECT_EQ(client().Get("/api/clips/30/motion.svg?first=1&last=2")->status, 404);
}

TEST_F(ServeTest, ConcurrentClientsGetTheSameAnswersFromOneIndex) {
    const json request = {{"sketch", json::parse(t_pose())}, {"count", 20}};
    const std::string expected = body_of(search(request)).at("results").dump();
    std::vector<std::thread> threads;
    std::vector<int> wrong(8, 0);
    for (int t = 0; t < 8; ++t)
        threads.emplace_back([&, t] {
            auto c = client();
            for (int i = 0; i < 25; ++i) {
                const auto r = c.Post("/api/search", request.dump(), "application/json");
                if (!r || r->status != 200 || body_of(r).at("results").dump() != expected) ++wrong[t];
            }
        });
    for (auto& t : threads) t.join();
    for (int t = 0; t < 8; ++t) EXPECT_EQ(wrong[t], 0) << "client " << t;
    // Eight workers, eight connections, one index read.
    EXPECT_EQ(body_of(client().Get("/api/info")).at("index_loads").get<long>(), 1);
}

TEST(Serve, StopsCleanlyOnSigint) {
    const fs::path dir = testing::fresh_temp_dir("s-serve-sigint");
    const fs::path db = testing::make_demo_database(dir);
    ServerProcess server({db.string(), "--port", "0", "--quiet"});
    ASSERT_GT(server.port(), 0) << server.printed();
    httplib::Client c("127.0.0.1", server.port());
    ASSERT_EQ(c.Get("/api/info")->status, 200);  // a keep-alive connection left open
    const auto start = std::chrono::steady_clock::now();
    EXPECT_EQ(server.stop(SIGINT), 0) << server.printed();
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
    EXPECT_NE(server.printed().find("SIGINT, stopping"), std::string::npos) << server.printed();
    fs::remove_all(dir);
}

TEST(Serve, CommandLineMistakesAndDatabasesItCannotServe) {
    const fs::path dir = testing::fresh_temp_dir("s-serve-args");
    std::string output;
    const auto run = [&](const std::string& args) {
        output.clear();
        return testing::run_command(serve_path().string() + " " + args, &output);
    };
    EXPECT_EQ(run(""), 2);
    EXPECT_NE(output.find("no database given"), std::string::npos) << output;
    EXPECT_EQ(run("x.db --port 70000"), 2);
    EXPECT_NE(output.find("--port: expected a port from 0 to 65535, got '70000'"), std::string::npos) << output;
    EXPECT_EQ(run("x.db --colour"), 2);
    EXPECT_NE(output.find("unknown option --colour"), std::string::npos) << output;
    EXPECT_EQ(run("--help"), 0);
    EXPECT_NE(output.find("usage: posesketch-serve DB"), std::string::npos);
    EXPECT_EQ(run("--version"), 0);
    EXPECT_EQ(output.rfind("posesketch-serve " + std::string(version()) + " (SQLite 3.", 0), 0u) << output;
    // A file that is not there is not created: the server never writes.
    const fs::path absent = dir / "absent.db";
    EXPECT_EQ(run(absent.string() + " --port 0"), 1);
    EXPECT_NE(output.find(absent.string() + ": cannot open"), std::string::npos) << output;
    EXPECT_FALSE(fs::exists(absent));
    // A database of something else.
    {
        SqlConnection other(dir / "other.db");
        other.value("CREATE TABLE t(x)");
    }
    EXPECT_EQ(run((dir / "other.db").string() + " --port 0"), 1);
    EXPECT_NE(output.find("no posesketch schema in this database"), std::string::npos) << output;
    fs::remove_all(dir);
}

}  // namespace
}  // namespace posesketch
