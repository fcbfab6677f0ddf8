#include "rig/rig_mapping.h"

#include <cctype>
#include <initializer_list>
#include <set>
#include <stdexcept>
#include <utility>

#include <nlohmann/json.hpp>

#include "json/json_input.h"

namespace posesketch {

namespace {

std::string lower(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

// Mixamo writes "mixamorig:LeftHand"; some tools chain scopes with '|'.
std::string_view strip_namespace(std::string_view name) {
    const auto cut = name.find_last_of(":|");
    return cut == std::string_view::npos ? name : name.substr(cut + 1);
}

bool contains(const std::string& haystack, const char* needle) {
    return haystack.find(needle) != std::string::npos;
}

bool contains_any(const std::string& haystack, std::initializer_list<const char*> needles) {
    for (const char* n : needles)
        if (contains(haystack, n)) return true;
    return false;
}

bool is_upper(char c) { return std::isupper(static_cast<unsigned char>(c)) != 0; }
bool is_lower(char c) { return std::islower(static_cast<unsigned char>(c)) != 0; }
bool is_alpha(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; }

// Lower-cased words of a name: split at non-letters and at camelCase humps,
// where an acronym ends before a capitalized word ("LHand" -> l, hand).
std::vector<std::string> words_of(std::string_view name) {
    std::vector<std::string> words;
    std::string current;
    auto flush = [&] {
        if (!current.empty()) words.push_back(lower(current));
        current.clear();
    };
    for (std::size_t i = 0; i < name.size(); ++i) {
        const char c = name[i];
        if (!is_alpha(c)) {
            flush();
            continue;
        }
        if (!current.empty() && is_upper(c)) {
            const char prev = current.back();
            const bool hump = is_lower(prev);
            const bool acronym_end = is_upper(prev) && i + 1 < name.size() && is_lower(name[i + 1]);
            if (hump || acronym_end) flush();
        }
        current += c;
    }
    flush();
    return words;
}

// Body words that raw CMU and similar rigs glue a side letter onto (lwrist,
// rfemur, lhipjoint). A side letter only counts before one of these, so that
// "lowerback" or "rest" says nothing about a side.
bool starts_with_body_word(std::string_view rest) {
    static const char* const kBodyWords[] = {
        "hand",  "wrist",   "foot",    "ankle",  "arm",   "forearm", "shoulder", "shldr",
        "elbow", "collar",  "clavicle", "humerus", "radius", "ulna",   "hip",      "thigh",
        "knee",  "shin",    "leg",     "upleg",  "femur", "tibia",   "calf",     "toe",
        "finger", "thumb",  "eye",     "buttock",
    };
    for (const char* w : kBodyWords)
        if (rest.substr(0, std::char_traits<char>::length(w)) == w) return true;
    return false;
}

struct WordSide {
    Side side = Side::none;
    std::size_t prefix = 0;  // letters of the word that say it: all of "left", 1 of "lwrist"
};

WordSide side_of_word(const std::string& w) {
    if (w == "l" || w == "left") return {Side::left, w.size()};
    if (w == "r" || w == "right") return {Side::right, w.size()};
    for (const auto& [prefix, side] : {std::pair<const char*, Side>{"left", Side::left},
                                       {"right", Side::right}, {"l", Side::left},
                                       {"r", Side::right}}) {
        const std::size_t n = std::char_traits<char>::length(prefix);
        if (w.size() > n && w.compare(0, n, prefix) == 0 &&
            starts_with_body_word(std::string_view(w).substr(n)))
            return {side, n};
    }
    return {};
}

bool is_end_site(const Joint& j) { return j.end_site || j.name.empty(); }

// METHOD §1: hands and feet, not the digits or end joints hanging off them.
bool names_digit_or_end(const std::string& lname) {
    return contains_any(lname, {"finger", "thumb", "index", "middle", "ring", "pinky", "toe", "end"});
}
bool names_wrist(const std::string& lname) {
    return contains_any(lname, {"hand", "wrist"}) && !names_digit_or_end(lname);
}
bool names_ankle(const std::string& lname) {
    return contains_any(lname, {"foot", "ankle"}) && !names_digit_or_end(lname);
}

int parent_of(const Skeleton& s, int j) {
    if (j < 0) return -1;
    const int p = s.joints[j].parent;
    return (p >= 0 && p < static_cast<int>(s.joints.size())) ? p : -1;
}

// Every joint's depth in one pass: a BVH lists each parent before its
// children. A joint whose parent does not come first (only a hand-built
// skeleton can have one) counts as a root, so that nothing loops.
std::vector<int> depths_of(const Skeleton& s) {
    std::vector<int> depth(s.joints.size(), 0);
    for (std::size_t j = 0; j < s.joints.size(); ++j) {
        const int p = s.joints[j].parent;
        if (p >= 0 && static_cast<std::size_t>(p) < j) depth[j] = depth[p] + 1;
    }
    return depth;
}

// METHOD §1's in-line helper joints. A joint's bone name: its words without
// the side (l, Left, the r of rhumerus) and without helper words, run
// together ("upperarm01.L" and "upperarm02.L" -> upperarm, "LeftForeArmRoll"
// -> forearm); marked when the name has a number or a helper word. A joint
// and its parent are pieces of one bone when their bone names are equal and
// one of them is marked: "LeftArm" and "LeftForeArm" stay two bones, and so
// do two unmarked joints whose names differ only by side.
struct BoneName {
    std::string stem;
    bool marked = false;
};

bool is_helper_word(const std::string& w) { return w == "twist" || w == "roll" || w == "split"; }

BoneName bone_name_of(const Joint& joint) {
    BoneName name;
    const std::string_view bare = strip_namespace(joint.name);
    for (char c : bare) name.marked |= std::isdigit(static_cast<unsigned char>(c)) != 0;
    for (const std::string& w : words_of(bare)) {
        if (is_helper_word(w)) {
            name.marked = true;
            continue;
        }
        name.stem += w.substr(side_of_word(w).prefix);
    }
    return name;
}

bool one_bone(const Joint& child, const Joint& parent) {
    if (is_end_site(child) || is_end_site(parent)) return false;
    const BoneName a = bone_name_of(child);
    const BoneName b = bone_name_of(parent);
    return !a.stem.empty() && a.stem == b.stem && (a.marked || b.marked);
}

// The first joint of the bone whose last piece is `last`: up the chain while
// parent and child are pieces of one bone.
int first_joint_of_bone(const Skeleton& s, int last) {
    int first = last;
    for (std::size_t steps = 0; first >= 0 && steps < s.joints.size(); ++steps) {
        const int p = parent_of(s, first);
        if (p < 0 || !one_bone(s.joints[first], s.joints[p])) break;
        first = p;
    }
    return first;
}

// The joint above the bone that ends at j, walking up: for a wrist, the
// elbow (the first joint of the forearm); for an elbow, the shoulder.
int start_of_bone_above(const Skeleton& s, int j) { return first_joint_of_bone(s, parent_of(s, j)); }

int lowest_common_ancestor(const Skeleton& s, int a, int b) {
    if (a < 0 || b < 0) return -1;
    std::set<int> ancestors_of_a;
    for (int j = a, guard = 0; j >= 0 && guard <= static_cast<int>(s.joints.size());
         j = parent_of(s, j), ++guard)
        ancestors_of_a.insert(j);
    for (int j = b, guard = 0; j >= 0 && guard <= static_cast<int>(s.joints.size());
         j = parent_of(s, j), ++guard)
        if (ancestors_of_a.count(j)) return j;
    return -1;
}

struct Shallowest {
    int joint = -1;
    int depth = 0;
    void offer(int j, int d) {
        if (joint < 0 || d < depth) {
            joint = j;
            depth = d;
        }
    }
};

struct NamedJoints {
    Shallowest wrist[2], ankle[2];  // [0] right, [1] left
    Shallowest head, neck;
};

NamedJoints find_named_joints(const Skeleton& s, const std::vector<int>& depth) {
    NamedJoints found;
    for (int j = 0; j < static_cast<int>(s.joints.size()); ++j) {
        const Joint& joint = s.joints[j];
        if (is_end_site(joint)) continue;
        const std::string_view bare = strip_namespace(joint.name);
        const std::string lname = lower(bare);
        const int d = depth[j];
        if (contains(lname, "head")) found.head.offer(j, d);
        if (contains(lname, "neck")) found.neck.offer(j, d);
        const bool wrist = names_wrist(lname);
        const bool ankle = names_ankle(lname);
        if (!wrist && !ankle) continue;
        const Side side = name_side(bare);
        if (side == Side::none) continue;
        const int k = side == Side::left ? 1 : 0;
        if (wrist) found.wrist[k].offer(j, d);
        if (ankle) found.ankle[k].offer(j, d);
    }
    return found;
}

// METHOD §1's leaf neck: from the shallowest joint named neck down through
// children named neck (the first in file order) to the last; that joint when
// it has no child joints (End Sites aside), else -1.
int leaf_of_neck_chain(const Skeleton& s, int neck) {
    if (neck < 0) return -1;
    const std::size_t n = s.joints.size();
    std::vector<int> neck_child(n, -1);
    std::vector<bool> has_child(n, false);
    for (std::size_t j = 0; j < n; ++j) {
        const int p = parent_of(s, static_cast<int>(j));
        if (p < 0 || is_end_site(s.joints[j])) continue;
        has_child[p] = true;
        if (neck_child[p] < 0 && contains(lower(strip_namespace(s.joints[j].name)), "neck"))
            neck_child[p] = static_cast<int>(j);
    }
    int last = neck;
    for (std::size_t steps = 0; neck_child[last] >= 0 && steps < n; ++steps) last = neck_child[last];
    return has_child[last] ? -1 : last;
}

int role_index(Role r) { return static_cast<int>(r); }

}  // namespace

Side name_side(std::string_view joint_name) {
    bool left = false, right = false;
    for (const std::string& w : words_of(strip_namespace(joint_name))) {
        const Side s = side_of_word(w).side;
        left |= s == Side::left;
        right |= s == Side::right;
    }
    if (left == right) return Side::none;
    return left ? Side::left : Side::right;
}

bool RigMapping::complete() const {
    for (int j : joint)
        if (j < 0) return false;
    return true;
}

std::vector<Role> RigMapping::missing() const {
    std::vector<Role> out;
    for (int i = 0; i < kRoleCount; ++i)
        if (joint[i] < 0) out.push_back(static_cast<Role>(i));
    return out;
}

std::string RigMapping::missing_text() const {
    std::string out;
    for (Role r : missing()) {
        if (!out.empty()) out += ", ";
        out += role_name(r);
    }
    return out;
}

RigMapping map_rig(const Skeleton& skeleton, const RoleOverrides& overrides) {
    RigMapping m;
    std::array<bool, kRoleCount> fixed{};
    for (const auto& [role, name] : overrides) {
        const int r = role_index(role);
        if (r < 0 || r >= kRoleCount) throw std::invalid_argument("role override: unknown role");
        const int j = skeleton.find(name);
        if (j < 0)
            throw std::invalid_argument(std::string("role override ") + role_name(role) +
                                        ": no joint named '" + name + "'");
        m.joint[r] = j;
        fixed[r] = true;
    }

    const NamedJoints named = find_named_joints(skeleton, depths_of(skeleton));
    auto set = [&](Role role, int joint) {
        if (!fixed[role_index(role)]) m.joint[role_index(role)] = joint;
    };

    // Each chain hangs from its end joint: a role takes the first joint of
    // the bone above its child role's final joint (its parent on a plain
    // rig), so overrides propagate up the chain.
    struct Chain {
        Role end, middle, top;
        const Shallowest& found;
    };
    const Chain chains[] = {
        {Role::right_wrist, Role::right_elbow, Role::right_shoulder, named.wrist[0]},
        {Role::left_wrist, Role::left_elbow, Role::left_shoulder, named.wrist[1]},
        {Role::right_ankle, Role::right_knee, Role::right_hip, named.ankle[0]},
        {Role::left_ankle, Role::left_knee, Role::left_hip, named.ankle[1]},
    };
    for (const Chain& c : chains) {
        set(c.end, c.found.joint);
        set(c.middle, start_of_bone_above(skeleton, m[c.end]));
        set(c.top, start_of_bone_above(skeleton, m[c.middle]));
    }

    set(Role::pelvis, lowest_common_ancestor(skeleton, m[Role::left_hip], m[Role::right_hip]));
    const int leaf_neck = named.head.joint < 0 ? leaf_of_neck_chain(skeleton, named.neck.joint) : -1;
    if (leaf_neck >= 0) {
        set(Role::head, leaf_neck);
        set(Role::neck, parent_of(skeleton, m[Role::head]));
    } else {
        set(Role::head, named.head.joint);
        set(Role::neck, named.neck.joint >= 0 ? named.neck.joint : parent_of(skeleton, m[Role::head]));
    }
    return m;
}

RoleOverrides parse_role_overrides(const std::string& json_text) {
    RoleOverrides out;
    if (json_text.find_first_not_of(" \t\r\n") == std::string::npos) return out;

    // Keys given twice, deep nesting and NUL bytes are refused there.
    const nlohmann::json doc = read_json_input(json_text, "role overrides");
    if (!doc.is_object())
        throw std::invalid_argument(std::string("role overrides: expected a JSON object of role names "
                                                "to joint names, got ") +
                                    doc.type_name());

    for (const auto& [key, value] : doc.items()) {
        const auto role = role_from_name(key);
        if (!role) {
            std::string known;
            for (int i = 0; i < kRoleCount; ++i)
                known += std::string(i ? ", " : "") + role_name(static_cast<Role>(i));
            throw std::invalid_argument("role overrides: unknown role '" + key + "' (roles are " +
                                        known + ")");
        }
        if (!value.is_string())
            throw std::invalid_argument("role overrides: " + key +
                                        ": expected a joint name string, got " + value.type_name());
        std::string joint = value.get<std::string>();
        if (joint.empty())
            throw std::invalid_argument("role overrides: " + key + ": the joint name is empty");
        out[*role] = std::move(joint);
    }
    return out;
}

std::string role_overrides_to_json(const RoleOverrides& overrides) {
    // ordered_json keeps insertion order; the map iterates in role order.
    nlohmann::ordered_json doc = nlohmann::ordered_json::object();
    for (const auto& [role, name] : overrides) doc[role_name(role)] = name;
    try {
        return doc.dump();
    } catch (const nlohmann::json::exception&) {
        throw std::invalid_argument("role overrides: a joint name is not valid UTF-8");
    }
}

}  // namespace posesketch
