// Keyframed values for the demo motions: hold before the first key and after
// the last, ease in and out between keys (zero velocity at every key), so
// every clip moves smoothly and starts and ends at rest.
#pragma once

#include <cmath>
#include <initializer_list>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include "demo_pose.h"

namespace posesketch::demo {

// 0 at 0, 1 at 1, flat at both ends.
inline double ease(double s) { return 0.5 - 0.5 * std::cos(s * 3.14159265358979323846); }

template <typename T>
class Track {
public:
    Track(std::initializer_list<std::pair<double, T>> keys) : keys_(keys) {}

    T at(double t) const {
        if (t <= keys_.front().first) return keys_.front().second;
        for (std::size_t i = 1; i < keys_.size(); ++i) {
            if (t <= keys_[i].first) {
                const auto& [t0, v0] = keys_[i - 1];
                const auto& [t1, v1] = keys_[i];
                return blend(v0, v1, ease((t - t0) / (t1 - t0)));
            }
        }
        return keys_.back().second;
    }

private:
    static double blend(double a, double b, double s) { return a + (b - a) * s; }
    static glm::dvec3 blend(const glm::dvec3& a, const glm::dvec3& b, double s) {
        return slerp_direction(a, b, s);
    }
    std::vector<std::pair<double, T>> keys_;
};

using ScalarTrack = Track<double>;
using DirectionTrack = Track<glm::dvec3>;

}  // namespace posesketch::demo
