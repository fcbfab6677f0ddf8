// Fuzz target for the BVH reader. Any input must either parse or raise a
// BvhError of the form "path:line: reason", short whatever the input; one
// that parses must survive write -> parse bit for bit.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "bvh/bvh_reader.h"
#include "bvh/bvh_writer.h"
#include "fuzz_targets.h"

namespace {

using posesketch::BvhError;
using posesketch::BvhReader;
using posesketch::MemorySource;
using posesketch::Skeleton;

struct Clip {
    Skeleton skeleton;
    posesketch::MotionHeader motion;
    std::vector<double> values;
};

Clip parse(std::string_view text) {
    MemorySource source(text);
    BvhReader reader(source, "fuzz.bvh");
    Clip clip;
    clip.skeleton = reader.read_header();
    clip.motion = reader.motion();
    std::vector<double> row(std::size_t(clip.skeleton.channel_count));
    while (reader.next_frame(row.data())) {
        if (reader.line() < 1) std::abort();
        clip.values.insert(clip.values.end(), row.begin(), row.end());
    }
    if (clip.values.size() != std::size_t(clip.motion.frame_count) * row.size()) std::abort();
    return clip;
}

void same_or_abort(const Clip& a, const Clip& b) {
    if (a.skeleton.joints.size() != b.skeleton.joints.size()) std::abort();
    if (a.skeleton.channel_count != b.skeleton.channel_count) std::abort();
    for (std::size_t i = 0; i < a.skeleton.joints.size(); ++i) {
        const auto& x = a.skeleton.joints[i];
        const auto& y = b.skeleton.joints[i];
        if (x.name != y.name || x.parent != y.parent || x.end_site != y.end_site || x.channels != y.channels ||
            x.first_channel != y.first_channel || std::memcmp(&x.offset, &y.offset, sizeof x.offset) != 0)
            std::abort();
    }
    if (a.motion.frame_count != b.motion.frame_count) std::abort();
    if (std::memcmp(&a.motion.frame_time, &b.motion.frame_time, sizeof(double)) != 0) std::abort();
    if (a.values.size() != b.values.size()) std::abort();
    if (!a.values.empty() && std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(double)) != 0)
        std::abort();
    if (a.skeleton.signature() != b.skeleton.signature()) std::abort();
}

}  // namespace

namespace posesketch::fuzz {

int bvh_reader(const std::uint8_t* data, std::size_t size) {
    std::string_view text(reinterpret_cast<const char*>(data), size);
    Clip clip;
    try {
        clip = parse(text);
    } catch (const BvhError& e) {
        const std::string what = e.what();
        const std::string prefix = "fuzz.bvh:" + std::to_string(e.line()) + ": ";
        if (e.line() < 1 || what.compare(0, prefix.size(), prefix) != 0 || e.reason().empty()) std::abort();
        abort_if_long(what);
        return 0;
    }
    std::ostringstream out;
    try {
        posesketch::write_bvh_header(out, clip.skeleton, clip.motion.frame_count, clip.motion.frame_time);
    } catch (const std::invalid_argument&) {
        // Only a name with a bare carriage return inside it cannot be written.
        for (const auto& j : clip.skeleton.joints)
            if (j.name.find('\r') != std::string::npos) return 0;
        std::abort();
    }
    const int n = clip.skeleton.channel_count;
    for (long f = 0; f < clip.motion.frame_count; ++f)
        posesketch::write_bvh_frame(out, clip.values.data() + f * n, n);
    same_or_abort(parse(out.str()), clip);
    return 0;
}

}  // namespace posesketch::fuzz
