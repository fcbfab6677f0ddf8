#include "bvh/bvh_writer.h"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace posesketch {

namespace {

// Longest shortest-round-trip double, "-2.2250738585072014e-308", is 24 chars.
constexpr std::size_t kNumberChars = 32;

char* put_number(char* out, double v) {
    if (!std::isfinite(v))
        throw std::invalid_argument("cannot write a non-finite number (nan or inf) to BVH");
    auto result = std::to_chars(out, out + kNumberChars, v);
    return result.ptr;
}

void write_indent(std::ostream& out, int depth) {
    for (int i = 0; i < depth; ++i) out.put('\t');
}

void write_offset(std::ostream& out, const glm::dvec3& offset, int depth) {
    write_indent(out, depth);
    out << "OFFSET " << format_number(offset.x) << ' ' << format_number(offset.y) << ' '
        << format_number(offset.z) << '\n';
}

// The writer nests joints by walking them in index order, which is only right
// when the array is a depth-first pre-order with channels numbered in that
// order: exactly what the reader produces. Anything else would come back from
// a re-read in another order, so it is refused instead of written wrongly.
void check_writable(const Skeleton& skeleton) {
    if (skeleton.joints.empty()) throw std::invalid_argument("cannot write a skeleton without joints");
    if (skeleton.joints[0].parent != -1 || skeleton.joints[0].end_site)
        throw std::invalid_argument("joint 0 must be the root joint");
    std::vector<int> open{0};
    int next_channel = 0;
    for (std::size_t i = 0; i < skeleton.joints.size(); ++i) {
        const Joint& j = skeleton.joints[i];
        if (i > 0) {
            if (j.parent < 0)
                throw std::invalid_argument("only one root joint can be written");
            while (!open.empty() && open.back() != j.parent) open.pop_back();
            if (open.empty())
                throw std::invalid_argument("joint " + std::to_string(i) +
                                            " is not in depth-first order after its parent");
            if (skeleton.joints[j.parent].end_site)
                throw std::invalid_argument("an End Site cannot have children");
            open.push_back(static_cast<int>(i));
        }
        if (j.end_site && !j.channels.empty())
            throw std::invalid_argument("an End Site cannot have channels");
        if (!j.end_site && j.name.empty())
            throw std::invalid_argument("joint " + std::to_string(i) + " has no name");
        if (!j.end_site && j.name.find_first_of("\r\n") != std::string::npos)
            throw std::invalid_argument("joint " + std::to_string(i) + " has a line break in its name");
        if (j.channels.size() > 6)
            throw std::invalid_argument("joint " + std::to_string(i) + " has more than 6 channels");
        if (j.first_channel != next_channel)
            throw std::invalid_argument("joint " + std::to_string(i) +
                                        " has channels out of file order");
        next_channel += static_cast<int>(j.channels.size());
    }
    if (next_channel != skeleton.channel_count)
        throw std::invalid_argument("channel_count does not match the joints' channels");
}

}  // namespace

std::string format_number(double v) {
    char buf[kNumberChars];
    char* end = put_number(buf, v);
    return std::string(buf, end);
}

void write_bvh_header(std::ostream& out, const Skeleton& skeleton, long frame_count,
                      double frame_time) {
    check_writable(skeleton);
    if (frame_count < 0) throw std::invalid_argument("frame count must not be negative");
    if (!(frame_time > 0.0) || !std::isfinite(frame_time))
        throw std::invalid_argument("frame time must be positive");
    const auto& joints = skeleton.joints;
    // Depth of each joint is the number of braces open around its body.
    std::vector<int> depth(joints.size(), 0);
    out << "HIERARCHY\n";
    for (std::size_t i = 0; i < joints.size(); ++i) {
        const Joint& j = joints[i];
        if (i > 0) {
            depth[i] = depth[j.parent] + 1;
            // Close every body that ended before this joint.
            int previous = depth[i - 1];
            for (int d = previous; d >= depth[i]; --d) {
                write_indent(out, d);
                out << "}\n";
            }
        }
        write_indent(out, depth[i]);
        if (j.end_site)
            out << "End Site\n";
        else
            out << (i == 0 ? "ROOT " : "JOINT ") << j.name << '\n';
        write_indent(out, depth[i]);
        out << "{\n";
        write_offset(out, j.offset, depth[i] + 1);
        if (!j.end_site) {
            write_indent(out, depth[i] + 1);
            out << "CHANNELS " << j.channels.size();
            for (Channel c : j.channels) out << ' ' << channel_name(c);
            out << '\n';
        }
    }
    for (int d = depth.back(); d >= 0; --d) {
        write_indent(out, d);
        out << "}\n";
    }
    out << "MOTION\nFrames: " << frame_count << "\nFrame Time: " << format_number(frame_time)
        << '\n';
}

void write_bvh_frame(std::ostream& out, const double* values, int count) {
    // One write per row: formatting into a stack buffer keeps the stream's
    // per-call overhead out of the loop.
    char buf[4096];
    std::size_t used = 0;
    for (int i = 0; i < count; ++i) {
        if (used + kNumberChars + 2 > sizeof buf) {
            out.write(buf, static_cast<std::streamsize>(used));
            used = 0;
        }
        if (i) buf[used++] = ' ';
        used = static_cast<std::size_t>(put_number(buf + used, values[i]) - buf);
    }
    buf[used++] = '\n';
    out.write(buf, static_cast<std::streamsize>(used));
}

}  // namespace posesketch
