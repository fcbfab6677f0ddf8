#include "bvh/skeleton.h"

#include "base/sha256.h"
#include "bvh/bvh_writer.h"

namespace posesketch {

const char* channel_name(Channel c) {
    switch (c) {
        case Channel::Xposition: return "Xposition";
        case Channel::Yposition: return "Yposition";
        case Channel::Zposition: return "Zposition";
        case Channel::Xrotation: return "Xrotation";
        case Channel::Yrotation: return "Yrotation";
        case Channel::Zrotation: return "Zrotation";
    }
    return "?";
}

std::optional<Channel> channel_from_name(std::string_view name) {
    static const Channel all[] = {Channel::Xposition, Channel::Yposition, Channel::Zposition,
                                  Channel::Xrotation, Channel::Yrotation, Channel::Zrotation};
    const auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; };
    for (Channel c : all) {
        const std::string_view spelled = channel_name(c);
        if (spelled.size() != name.size()) continue;
        bool same = true;
        for (std::size_t i = 0; i < name.size() && same; ++i) same = lower(name[i]) == lower(spelled[i]);
        if (same) return c;
    }
    return std::nullopt;
}

bool is_rotation(Channel c) {
    return c == Channel::Xrotation || c == Channel::Yrotation || c == Channel::Zrotation;
}

int channel_axis(Channel c) {
    switch (c) {
        case Channel::Xposition:
        case Channel::Xrotation: return 0;
        case Channel::Yposition:
        case Channel::Yrotation: return 1;
        case Channel::Zposition:
        case Channel::Zrotation: return 2;
    }
    return 0;
}

int Skeleton::find(std::string_view name) const {
    for (std::size_t i = 0; i < joints.size(); ++i)
        if (!joints[i].end_site && joints[i].name == name) return static_cast<int>(i);
    return -1;
}

std::string Skeleton::channel_list(int joint) const {
    std::string out;
    for (Channel c : joints.at(joint).channels) {
        if (!out.empty()) out += ' ';
        out += channel_name(c);
    }
    return out;
}

std::string Skeleton::signature() const {
    // Names are length-prefixed so that no name, whatever characters it holds,
    // can make two different hierarchies produce the same text.
    std::string text = "posesketch-skeleton-v1\n";
    for (const Joint& j : joints) {
        text += j.end_site ? "end" : "joint";
        text += ' ';
        text += std::to_string(j.name.size());
        text += ':';
        text += j.name;
        text += " parent ";
        text += std::to_string(j.parent);
        text += " offset ";
        text += format_number(j.offset.x);
        text += ' ';
        text += format_number(j.offset.y);
        text += ' ';
        text += format_number(j.offset.z);
        text += " channels ";
        text += std::to_string(j.channels.size());
        for (Channel c : j.channels) {
            text += ' ';
            text += channel_name(c);
        }
        text += '\n';
    }
    Sha256 sha;
    sha.update(text.data(), text.size());
    return sha.hex_digest();
}

}  // namespace posesketch
