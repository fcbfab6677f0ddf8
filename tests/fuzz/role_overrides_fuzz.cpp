// Fuzz target for role overrides as users give them (the loader's --roles
// file, bvh_import's "roles"): read with the bounds of every JSON input,
// written in canonical form and read back the same, and a rig mapped with
// them. Anything else is refused with a std::invalid_argument.
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "../extension/test_clips.h"
#include "bvh/bvh_reader.h"
#include "fuzz_targets.h"
#include "ingest.h"
#include "rig/rig_mapping.h"

namespace posesketch::fuzz {

namespace {

const Skeleton& humanoid() {
    static const Skeleton skeleton = [] {
        const std::string text = testing::make_clip({}).text;
        MemorySource source(text);
        BvhReader reader(source, "humanoid.bvh");
        return reader.read_header();
    }();
    return skeleton;
}

}  // namespace

int role_overrides(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    RoleOverrides overrides;
    try {
        overrides = read_role_overrides(text);
    } catch (const std::invalid_argument& e) {
        abort_if_long(e.what());
        return 0;
    }
    std::string canonical;
    try {
        canonical = role_overrides_to_json(overrides);
    } catch (const std::invalid_argument&) {
        return 0;  // a joint name that is not UTF-8 cannot be stored, and says so
    }
    if (read_role_overrides(canonical) != overrides) std::abort();
    try {
        const RigMapping mapping = map_rig(humanoid(), overrides);
        for (int r = 0; r < kRoleCount; ++r)
            if (mapping.joint[r] < -1 || mapping.joint[r] >= static_cast<int>(humanoid().joints.size())) std::abort();
    } catch (const std::invalid_argument&) {
        // A joint the skeleton does not have.
    }
    return 0;
}

}  // namespace posesketch::fuzz
