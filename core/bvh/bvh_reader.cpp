// The BVH reader (bvh_reader.h): a scanner of the file's bytes and, over it,
// the grammar of the format.
#include "bvh/bvh_reader.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <optional>
#include <system_error>
#include <unordered_map>

#include "base/excerpt.h"

namespace posesketch {

namespace {

// Large enough that a read call brings thousands of rows; small enough that
// the reader's footprint does not depend on the file.
constexpr std::size_t kBufferSize = 256 * 1024;

inline bool is_blank(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}
inline bool is_space(char c) { return is_blank(c) || c == '\n'; }
inline bool is_digit(char c) { return c >= '0' && c <= '9'; }

char lower(char c) { return (c >= 'A' && c <= 'Z') ? char(c - 'A' + 'a') : c; }

bool iequals(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (lower(a[i]) != lower(b[i])) return false;
    return true;
}

bool istarts_with(std::string_view s, std::string_view prefix) {
    return s.size() >= prefix.size() && iequals(s.substr(0, prefix.size()), prefix);
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
    return s;
}

// A token as it appears in a message: quoted, shortened, with bytes that
// would garble a terminal shown as \xNN.
std::string quote(std::string_view token) { return quoted_excerpt(token); }

// A carriage return that does not end its line: the file breaks lines with
// CR alone (classic Mac OS), which would otherwise read as one long line.
bool has_bare_carriage_return(std::string_view text) {
    for (std::size_t i = 0; i + 1 < text.size(); ++i)
        if (text[i] == '\r' && text[i + 1] != '\r') return true;
    return false;
}

constexpr const char* kCarriageReturnsOnly =
    "the line breaks are bare carriage returns (CR, as classic Mac OS wrote them): convert them to LF or CRLF";

enum class NumberStatus { ok, not_a_number, out_of_range };

// Clinger's fast path: a decimal of at most 19 digits whose integer mantissa m
// is at most 2^53 and whose power of ten p is at most 22 in magnitude is
// exactly m * 10^p or m / 10^p, both operands exact, so one IEEE operation
// gives the correctly rounded double, the same bits std::from_chars gives.
// Nearly every mocap value qualifies; anything else (a longer token, a tiny
// exponent, an error, a token cut by the buffer's end) returns false and goes
// to from_chars. `end` holds a space-like sentinel, which stops every scan.
constexpr double kPowersOfTen[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                     1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                     1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

inline bool fast_decimal(const char*& p, const char* end, double& out) {
    const char* s = p;
    const bool negative = *s == '-';
    if (negative || *s == '+') ++s;
    std::uint64_t mantissa = 0;
    const char* digits_start = s;
    while (is_digit(*s)) mantissa = mantissa * 10 + std::uint64_t(*s++ - '0');
    long digits = s - digits_start;
    long exponent = 0;
    if (*s == '.') {
        const char* fraction_start = ++s;
        while (is_digit(*s)) mantissa = mantissa * 10 + std::uint64_t(*s++ - '0');
        exponent = -(s - fraction_start);
        digits -= exponent;
    }
    if (digits == 0 || digits > 19) return false;
    if ((*s | 0x20) == 'e') {
        ++s;
        const bool exponent_negative = *s == '-';
        if (exponent_negative || *s == '+') ++s;
        if (!is_digit(*s)) return false;
        long written = 0;
        while (is_digit(*s)) {
            if (written < 100000) written = written * 10 + (*s - '0');
            ++s;
        }
        exponent += exponent_negative ? -written : written;
    }
    if (s == end || !is_space(*s)) return false;
    if (mantissa > (std::uint64_t(1) << 53) || exponent < -22 || exponent > 22) return false;
    double v = double(mantissa);
    v = exponent < 0 ? v / kPowersOfTen[-exponent] : v * kPowersOfTen[exponent];
    out = negative ? -v : v;
    p = s;
    return true;
}

// The one number grammar of the format: what std::from_chars reads (so no
// locale), restricted to finite values written as digits. from_chars alone
// would take "nan", "inf" and the "-1" of "-1.#IND", and would not take "+1".
NumberStatus parse_number(std::string_view token, double& value) {
    const char* first = token.data();
    const char* last = first + token.size();
    if (first == last) return NumberStatus::not_a_number;
    const char* digits = first;
    if (*first == '+') {
        ++first;
        digits = first;
    } else if (*first == '-') {
        digits = first + 1;
    }
    if (digits == last || !(is_digit(*digits) || *digits == '.')) return NumberStatus::not_a_number;
    auto r = std::from_chars(first, last, value);
    if (r.ec == std::errc::result_out_of_range) return NumberStatus::out_of_range;
    if (r.ec != std::errc() || r.ptr != last) return NumberStatus::not_a_number;
    return std::isfinite(value) ? NumberStatus::ok : NumberStatus::not_a_number;
}

bool parse_whole_number(std::string_view token, long& value) {
    const char* first = token.data();
    const char* last = first + token.size();
    const char* digits = first;
    if (first != last && *first == '+') digits = ++first;
    else if (first != last && *first == '-') ++digits;
    if (digits == last || !is_digit(*digits)) return false;
    auto r = std::from_chars(first, last, value);
    return r.ec == std::errc() && r.ptr == last;
}

// Splits one hierarchy line into words; braces are words of their own even
// when written against a keyword ("End Site{").
class Words {
public:
    explicit Words(std::string_view line) : rest_(line) {}

    bool next(std::string_view& word) {
        while (!rest_.empty() && is_space(rest_.front())) rest_.remove_prefix(1);
        if (rest_.empty()) return false;
        std::size_t n = 1;
        if (rest_.front() != '{' && rest_.front() != '}')
            while (n < rest_.size() && !is_space(rest_[n]) && rest_[n] != '{' && rest_[n] != '}') ++n;
        word = rest_.substr(0, n);
        rest_.remove_prefix(n);
        return true;
    }
    bool peek(std::string_view& word) {
        Words copy = *this;
        return copy.next(word);
    }
    // Everything not yet taken, for names that run to the end of the line.
    std::string_view take_rest() {
        std::string_view r = rest_;
        rest_ = {};
        return r;
    }
    void set_rest(std::string_view r) { rest_ = r; }

private:
    std::string_view rest_;
};

}  // namespace

BvhError::BvhError(const std::string& path, long line, const std::string& reason)
    : std::runtime_error(path + ":" + std::to_string(line) + ": " + reason),
      path_(path),
      line_(line),
      reason_(reason) {}

namespace {

// The bytes of a BVH file as the grammar (BvhReader::Impl) reads them: whole
// lines for the hierarchy and header, tokens and numbers straight from the
// buffer for the motion, with the line number of the text at pos. It knows
// nothing of BVH but that numbers are its values.
class BvhScanner {
public:
    BvhScanner(ByteSource& s, std::string p) : source(s), path(std::move(p)), buf(new char[kBufferSize + 1]) {
        pos = end = buf.get();
        *end = '\n';
    }

    ByteSource& source;
    std::string path;
    // One byte past the data always holds '\n', so scanning loops stop at the
    // end of the data without a bounds test of their own.
    std::unique_ptr<char[]> buf;
    char* pos;
    char* end;
    bool eof = false;
    std::uint64_t total_bytes = 0;
    char last_byte = '\n';
    long line = 1;  // line number of the text at pos

    [[noreturn]] void fail(long at, const std::string& reason) const { throw BvhError(path, at, reason); }

    // The last line of the file, where an unexpected end is reported.
    long eof_line() const {
        long l = last_byte == '\n' ? line - 1 : line;
        return l < 1 ? 1 : l;
    }

    // Slides [keep, end) to the front of the buffer and appends what the source
    // gives; returns where keep now is. Only called before eof.
    char* refill(char* keep, long at) {
        // keep never passes end; the test lets the compiler see memmove's bound is sane.
        std::size_t kept = keep < end ? static_cast<std::size_t>(end - keep) : 0;
        if (kept == kBufferSize) {
            if (has_bare_carriage_return(std::string_view(keep, kept))) fail(at, kCarriageReturnsOnly);
            fail(at, "a line or value longer than " + std::to_string(kBufferSize) + " bytes");
        }
        if (kept) std::memmove(buf.get(), keep, kept);
        end = buf.get() + kept;
        std::size_t got = source.read(end, kBufferSize - kept);
        if (got == 0) {
            eof = true;
        } else {
            total_bytes += got;
            last_byte = end[got - 1];
            end += got;
        }
        *end = '\n';
        return buf.get();
    }

    // The next line without its line break; false at the end of the input.
    bool next_line(std::string_view& out, long& at) {
        for (;;) {
            if (pos < end) {
                if (auto* nl = static_cast<char*>(std::memchr(pos, '\n', std::size_t(end - pos)))) {
                    out = std::string_view(pos, std::size_t(nl - pos));
                    pos = nl + 1;
                    at = line++;
                    return true;
                }
            }
            if (eof) {
                if (pos == end) return false;
                out = std::string_view(pos, std::size_t(end - pos));
                pos = end;
                at = line;
                return true;
            }
            pos = refill(pos, line);
        }
    }

    // The next line that is not blank, or false at the end of the input.
    bool next_content_line(std::string_view& out, long& at) {
        while (next_line(out, at)) {
            out = trim(out);
            if (!out.empty()) return true;
        }
        return false;
    }

    enum class Within { file, row };

    // Moves p past blanks to the next token (true), or to the end of input
    // (false). Within::file goes on past line breaks; Within::row stops just
    // past the row's line break (false). A template parameter, so that the
    // call made after every value compiles to the same tight loop as before.
    template <Within kWithin>
    bool to_next_token(char*& p) {
        for (;;) {
            while (is_blank(*p)) ++p;
            if (*p != '\n') return true;
            if (p < end) {
                ++p;
                ++line;
                if (kWithin == Within::row) return false;
                continue;
            }
            if (eof) return false;
            // p is at the end of the data: nothing is kept, so refill cannot
            // fail and the line it is given does not matter.
            p = refill(p, line);
        }
    }

    // Reads the number at p (not at a space). On success p is after it; on
    // failure [token, p) is the whole offending token. A token cut by the
    // buffer's end is completed by a refill first, so a number is never split
    // and a bad token is only judged once it is seen whole, by the same
    // grammar as every other number of the file.
    NumberStatus read_value(char*& p, double& value, long at, const char*& token) {
        const char* fast = p;
        if (fast_decimal(fast, end, value)) {
            p = const_cast<char*>(fast);
            return NumberStatus::ok;
        }
        char* token_end = p;
        for (;;) {
            while (!is_space(*token_end)) ++token_end;
            if (token_end != end || eof) break;
            const std::size_t scanned = std::size_t(token_end - p);
            p = refill(p, at);
            token_end = p + scanned;
        }
        token = p;
        const NumberStatus status = parse_number(std::string_view(p, std::size_t(token_end - p)), value);
        p = token_end;
        return status;
    }

};

}  // namespace

// The grammar of BVH over the scanner: HIERARCHY, MOTION's header, then the
// frame rows, each checked against the skeleton it announced.
struct BvhReader::Impl {
    Impl(ByteSource& s, std::string p, const BvhLimits& l) : scan(s, std::move(p)), limits(l) {}

    BvhScanner scan;
    BvhLimits limits;
    std::vector<ClipWarning> warnings;

    Skeleton skeleton;
    MotionHeader motion;
    bool header_read = false;
    bool finished = false;
    long rows_read = 0;
    long last_row_line = 0;
    std::vector<double> extra_row;  // where a row past the announced ones is read, then dropped

    [[noreturn]] void fail(long at, const std::string& reason) const { scan.fail(at, reason); }

    // ---- the hierarchy and motion header, one line at a time ----------------

    enum class State { start, expect_root, expect_brace, in_body, after_root };

    struct Open {
        int joint;
        bool has_offset = false;
        bool has_channels = false;
        bool has_children = false;
    };

    std::string joint_label(int j) const {
        const Joint& joint = skeleton.joints[std::size_t(j)];
        if (joint.end_site)
            return "End Site of " + quote(skeleton.joints[std::size_t(joint.parent)].name);
        return "joint " + quote(joint.name);
    }

    // Checked as each joint is added, so that nothing grows past a limit.
    void check_limits(long at, std::size_t depth) {
        const int j = static_cast<int>(skeleton.joints.size()) - 1;
        if (static_cast<long>(skeleton.joints.size()) > limits.max_joints)
            fail(at, "too many joints: " + joint_label(j) + " is joint " + std::to_string(skeleton.joints.size()) +
                         ", over the limit of " + std::to_string(limits.max_joints) +
                         " (End Sites count; raise it with the max_joints option, --max-joints)");
        if (static_cast<long>(depth) > limits.max_depth)
            fail(at, "hierarchy too deep: " + joint_label(j) + " is " + std::to_string(depth) +
                         " levels below ROOT, over the limit of " + std::to_string(limits.max_depth) +
                         " (raise it with the max_depth option, --max-depth)");
    }

    void parse_hierarchy() {
        State state = State::start;
        std::vector<Open> open;
        std::unordered_map<std::string, long> name_lines;
        std::string_view text;
        long at = 1;
        bool first_line = true;

        auto add_joint = [&](std::string name, bool end_site) {
            Joint j;
            j.name = std::move(name);
            j.end_site = end_site;
            j.parent = open.empty() ? -1 : open.back().joint;
            j.first_channel = skeleton.channel_count;
            if (!open.empty()) open.back().has_children = true;
            skeleton.joints.push_back(std::move(j));
            open.push_back(Open{static_cast<int>(skeleton.joints.size() - 1)});
            check_limits(at, open.size() - 1);
        };
        // ROOT and JOINT names run to the end of the line or to a '{'.
        auto begin_named = [&](Words& words, const char* keyword) {
            std::string_view rest = words.take_rest();
            std::size_t brace = rest.find('{');
            std::string_view name = trim(rest.substr(0, brace));
            if (name.empty()) fail(at, std::string(keyword) + " without a name");
            std::string owned(name);
            auto [it, fresh] = name_lines.emplace(owned, at);
            if (!fresh)
                fail(at, "duplicate joint name " + quote(name) + " (first defined at line " +
                             std::to_string(it->second) + ")");
            add_joint(std::move(owned), false);
            state = State::expect_brace;
            if (brace != std::string_view::npos) words.set_rest(rest.substr(brace));
        };

        while (scan.next_line(text, at)) {
            if (first_line) {
                first_line = false;
                // A UTF-8 byte order mark, as some Windows tools write.
                if (text.size() >= 3 && std::memcmp(text.data(), "\xEF\xBB\xBF", 3) == 0)
                    text.remove_prefix(3);
                if (has_bare_carriage_return(text)) fail(at, kCarriageReturnsOnly);
            }
            Words words(text);
            std::string_view w;
            while (words.next(w)) {
                switch (state) {
                    case State::start:
                        // Nothing of a file that is not BVH is shown: bvh_import
                        // may be pointed at any file the process can read.
                        if (!iequals(w, "HIERARCHY"))
                            fail(at, "not a BVH file: it does not start with HIERARCHY");
                        state = State::expect_root;
                        break;

                    case State::expect_root:
                        if (!iequals(w, "ROOT")) fail(at, "expected ROOT after HIERARCHY, found " + quote(w));
                        begin_named(words, "ROOT");
                        break;

                    case State::expect_brace:
                        if (w != "{")
                            fail(at, "expected '{' after " + joint_label(open.back().joint) + ", found " +
                                         quote(w));
                        state = State::in_body;
                        break;

                    case State::in_body: {
                        Open& body = open.back();
                        Joint& joint = skeleton.joints[std::size_t(body.joint)];
                        if (iequals(w, "OFFSET")) {
                            if (body.has_offset) fail(at, "second OFFSET in " + joint_label(body.joint));
                            if (body.has_children)
                                fail(at, "OFFSET of " + joint_label(body.joint) +
                                             " must come before its child joints");
                            double xyz[3];
                            for (int i = 0; i < 3; ++i) {
                                std::string_view v;
                                if (!words.next(v) || v == "{" || v == "}")
                                    fail(at, "OFFSET needs 3 numbers on its line, found " + std::to_string(i));
                                NumberStatus s = parse_number(v, xyz[i]);
                                if (s == NumberStatus::out_of_range)
                                    fail(at, "number out of range in OFFSET: " + quote(v));
                                if (s != NumberStatus::ok)
                                    fail(at, "expected a number in OFFSET, found " + quote(v));
                            }
                            joint.offset = glm::dvec3(xyz[0], xyz[1], xyz[2]);
                            body.has_offset = true;
                        } else if (iequals(w, "CHANNELS")) {
                            if (joint.end_site) fail(at, "an End Site cannot have CHANNELS");
                            if (body.has_channels) fail(at, "second CHANNELS line in " + joint_label(body.joint));
                            if (body.has_children)
                                fail(at, "CHANNELS of " + joint_label(body.joint) +
                                             " must come before its child joints");
                            parse_channels(words, joint, at);
                            body.has_channels = true;
                        } else if (iequals(w, "JOINT") || iequals(w, "End")) {
                            if (joint.end_site)
                                fail(at, "an End Site cannot contain " +
                                             std::string(iequals(w, "JOINT") ? "a JOINT" : "an End Site"));
                            if (!body.has_offset)
                                fail(at, joint_label(body.joint) + " needs an OFFSET before its first child");
                            if (iequals(w, "JOINT")) {
                                begin_named(words, "JOINT");
                            } else {
                                begin_end_site(words, at);
                                add_joint(std::string(), true);
                                state = State::expect_brace;
                            }
                        } else if (w == "}") {
                            if (!body.has_offset) fail(at, joint_label(body.joint) + " has no OFFSET");
                            open.pop_back();
                            if (open.empty()) state = State::after_root;
                        } else if (iequals(w, "ROOT")) {
                            fail(at, "ROOT inside " + joint_label(body.joint) +
                                         ": only one ROOT per file is supported");
                        } else if (iequals(w, "MOTION")) {
                            fail(at, "expected '}' to close " + joint_label(body.joint) + " before MOTION");
                        } else {
                            fail(at, "expected OFFSET, CHANNELS, JOINT, End Site or '}' in " +
                                         joint_label(body.joint) + ", found " + quote(w));
                        }
                        break;
                    }

                    case State::after_root:
                        if (iequals(w, "MOTION")) {
                            if (words.next(w)) fail(at, "unexpected " + quote(w) + " after MOTION");
                            return;
                        }
                        if (iequals(w, "ROOT"))
                            fail(at, "a second ROOT: only one skeleton per file is supported");
                        if (w == "}") fail(at, "unbalanced '}': the ROOT joint is already closed");
                        fail(at, "expected MOTION after the hierarchy, found " + quote(w));
                }
            }
        }

        long last = scan.eof_line();
        switch (state) {
            case State::start:
                if (scan.total_bytes == 0) fail(1, "empty file, expected HIERARCHY");
                fail(last, "expected HIERARCHY, found only white space");
            case State::expect_root: fail(last, "unexpected end of file, expected ROOT");
            case State::expect_brace:
            case State::in_body:
                fail(last, "unexpected end of file inside the hierarchy: " + joint_label(open.back().joint) +
                               " is not closed");
            case State::after_root: fail(last, "unexpected end of file, expected MOTION");
        }
    }

    // After "End": "Site", then up to a brace nothing in the format, though
    // some viewers write a name there ("End Site Head_end", "End Site4"). An
    // End Site has no name in BVH, so one is dropped with a warning.
    void begin_end_site(Words& words, long at) {
        std::string_view rest = words.take_rest();
        while (!rest.empty() && is_space(rest.front())) rest.remove_prefix(1);
        if (!istarts_with(rest, "Site")) fail(at, "expected 'End Site', found 'End' without 'Site'");
        rest.remove_prefix(4);
        const std::size_t brace = rest.find_first_of("{}");
        const std::string_view name = trim(rest.substr(0, brace));
        if (brace != std::string_view::npos) words.set_rest(rest.substr(brace));
        if (!name.empty())
            warnings.push_back({WarningKind::named_end_site, at,
                                "End Site followed by a name, " + quote(name) +
                                    ": End Sites have no name in BVH, so it is ignored"});
    }

    void parse_channels(Words& words, Joint& joint, long at) {
        std::string_view count_word;
        long count = -1;
        if (!words.next(count_word) || !parse_whole_number(count_word, count))
            fail(at, "expected a channel count (a whole number 0 to 6) after CHANNELS, found " +
                         (count_word.empty() ? std::string("nothing") : quote(count_word)));
        if (count < 0 || count > 6)
            fail(at, "CHANNELS count must be 0 to 6, found " + std::to_string(count));
        std::string_view w;
        long listed = 0;
        while (words.peek(w) && w != "{" && w != "}") {
            words.next(w);
            const std::optional<Channel> named = channel_from_name(w);
            if (!named)
                fail(at, "unknown channel " + quote(w) +
                             ", expected Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation");
            const Channel c = *named;
            for (Channel seen : joint.channels)
                if (seen == c) fail(at, "channel " + std::string(channel_name(c)) + " listed twice in joint " +
                                            quote(joint.name));
            ++listed;
            if (listed <= 6) joint.channels.push_back(c);
        }
        if (listed != count)
            fail(at, "CHANNELS " + std::to_string(count) + " lists " + std::to_string(listed) +
                         " channel name" + (listed == 1 ? "" : "s"));
        joint.first_channel = skeleton.channel_count;
        skeleton.channel_count += static_cast<int>(count);
    }

    void parse_motion_header() {
        std::string_view text;
        long at = 0;
        if (!scan.next_content_line(text, at)) fail(scan.eof_line(), "unexpected end of file, expected 'Frames:'");
        if (!istarts_with(text, "Frames"))
            fail(at, "expected 'Frames:' after MOTION, found " + quote(text));
        std::string_view rest = trim(text.substr(6));
        if (rest.empty() || rest.front() != ':') fail(at, "expected 'Frames:' after MOTION, found " + quote(text));
        rest = trim(rest.substr(1));
        long frames = 0;
        if (!parse_whole_number(rest, frames))
            fail(at, "expected a whole number of frames after 'Frames:', found " +
                         (rest.empty() ? std::string("nothing") : quote(rest)));
        if (frames < 0) fail(at, "'Frames:' must not be negative, found " + std::to_string(frames));
        if (frames > 0 && skeleton.channel_count == 0)
            fail(at, "'Frames: " + std::to_string(frames) + "' but the hierarchy has no channels");
        motion.frame_count = frames;

        if (!scan.next_content_line(text, at))
            fail(scan.eof_line(), "unexpected end of file, expected 'Frame Time:'");
        bool matched = istarts_with(text, "Frame");
        if (matched) {
            rest = trim(text.substr(5));
            matched = istarts_with(rest, "Time");
            if (matched) rest = trim(rest.substr(4));
            matched = matched && !rest.empty() && rest.front() == ':';
        }
        if (!matched) fail(at, "expected 'Frame Time:' after 'Frames:', found " + quote(text));
        rest = trim(rest.substr(1));
        double frame_time = 0;
        NumberStatus s = parse_number(rest, frame_time);
        if (s == NumberStatus::out_of_range) fail(at, "number out of range after 'Frame Time:': " + quote(rest));
        if (s != NumberStatus::ok)
            fail(at, "expected a number after 'Frame Time:', found " +
                         (rest.empty() ? std::string("nothing") : quote(rest)));
        if (!(frame_time > 0)) fail(at, "'Frame Time:' must be positive, found " + quote(rest));
        motion.frame_time = frame_time;
    }

    // ---- the motion, straight from the buffer ------------------------------

    // After the announced rows: true when another row starts there (a number
    // follows; pos is left on it), false at the end of the input. Any other
    // text is an error.
    bool row_follows() {
        char* p = scan.pos;
        if (!scan.to_next_token<BvhScanner::Within::file>(p)) {
            scan.pos = p;
            return false;
        }
        const long at = scan.line;
        double v;
        const char* token = p;
        NumberStatus status = scan.read_value(p, v, at, token);
        if (status == NumberStatus::not_a_number)
            fail(at, "unexpected text after the last frame: " + quote(std::string_view(token, std::size_t(p - token))));
        // A refill may have moved the buffer; token is where the number starts now.
        scan.pos = const_cast<char*>(token);
        return true;
    }

    bool next_frame(double* values) {
        if (finished) return false;
        // One row more than "Frames:" announces (assimp ships such a file as a
        // test model, and reads the announced count): it is read and checked
        // like any other row, into a scratch row, and dropped with a warning.
        const bool extra = rows_read == motion.frame_count;
        if (extra) {
            if (!row_follows()) {
                finished = true;
                return false;
            }
            extra_row.resize(static_cast<std::size_t>(skeleton.channel_count));
            values = extra_row.data();
        }
        char* p = scan.pos;
        if (!scan.to_next_token<BvhScanner::Within::file>(p))
            fail(scan.eof_line(), "unexpected end of file: 'Frames:' announced " + std::to_string(motion.frame_count) +
                                 " frames, found " + std::to_string(rows_read));
        const long row_line = scan.line;
        const int expected = skeleton.channel_count;
        long count = 0;
        do {
            // A row longer than the skeleton's is an error as soon as it
            // shows, not after reading on to its end (which may be far).
            if (count == expected)
                fail(row_line, "frame row has more values than the " + std::to_string(expected) + " expected");
            const char* token = p;
            NumberStatus status = scan.read_value(p, values[count], row_line, token);
            if (status != NumberStatus::ok) {
                std::string_view t(token, std::size_t(p - token));
                if (status == NumberStatus::out_of_range)
                    fail(row_line, "number out of range in frame row: " + quote(t));
                fail(row_line, "expected a number in frame row, found " + quote(t));
            }
            ++count;
        } while (scan.to_next_token<BvhScanner::Within::row>(p));
        scan.pos = p;
        // A short row that the file ends in, without its line break: the
        // file was cut (a copy or download that stopped).
        if (count != expected && p == scan.end && scan.eof && scan.last_byte != '\n')
            fail(row_line, "unexpected end of file in the middle of frame row " + std::to_string(rows_read + 1) +
                               " of " + std::to_string(motion.frame_count) + " (" + std::to_string(count) +
                               " of its " + std::to_string(expected) + " values)");
        if (count != expected)
            fail(row_line, "frame row has " + std::to_string(count) + " value" + (count == 1 ? "" : "s") +
                               ", expected " + std::to_string(expected));
        if (extra) {
            const std::string announced = std::to_string(motion.frame_count);
            if (row_follows())
                fail(scan.line, "more frame rows than the " + announced +
                               " announced by 'Frames:' (one extra row is ignored with a warning; this is a second)");
            warnings.push_back({WarningKind::extra_frame_row, row_line,
                                "one frame row more than the " + announced + " announced by 'Frames:': the " +
                                    announced + " announced frames are imported, this row is ignored"});
            finished = true;
            return false;
        }
        ++rows_read;
        last_row_line = row_line;
        return true;
    }
};

BvhReader::BvhReader(ByteSource& source, std::string display_path, const BvhLimits& limits)
    : impl_(std::make_unique<Impl>(source, std::move(display_path), limits)) {}

BvhReader::~BvhReader() = default;

const Skeleton& BvhReader::read_header() {
    if (impl_->header_read) throw std::logic_error("BvhReader::read_header called twice");
    impl_->parse_hierarchy();
    impl_->parse_motion_header();
    impl_->header_read = true;
    return impl_->skeleton;
}

const Skeleton& BvhReader::skeleton() const { return impl_->skeleton; }

const MotionHeader& BvhReader::motion() const { return impl_->motion; }

bool BvhReader::next_frame(double* values) {
    if (!impl_->header_read) throw std::logic_error("BvhReader::next_frame called before read_header");
    return impl_->next_frame(values);
}

long BvhReader::line() const { return impl_->last_row_line; }

const std::vector<ClipWarning>& BvhReader::warnings() const { return impl_->warnings; }

}  // namespace posesketch
