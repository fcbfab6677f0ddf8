// A streaming BVH reader: the hierarchy is parsed whole, the motion one frame
// at a time, so memory is bounded by the hierarchy and not by the file.
//
// Every error is a BvhError whose what() reads "path:line: what was expected".
// What the reader accepts but finds odd (one frame row more than "Frames:"
// announces, a named End Site) it reports as warnings.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/byte_source.h"
#include "base/clip_warning.h"
#include "bvh/skeleton.h"

namespace posesketch {

class BvhError : public std::runtime_error {
public:
    BvhError(const std::string& path, long line, const std::string& reason);
    const std::string& path() const { return path_; }
    long line() const { return line_; }
    const std::string& reason() const { return reason_; }

private:
    std::string path_;
    long line_;
    std::string reason_;
};

struct MotionHeader {
    long frame_count = 0;     // from "Frames:"; 0 is allowed (a rest pose only)
    double frame_time = 0.0;  // seconds, > 0
};

// Bounds on the hierarchy, checked as it is read: past them a file is
// rejected at the line of the joint that exceeds them, before any work over
// the skeleton. Real rigs stay far below (the shared corpus: at most 101
// joints, 12 levels); a file made to be hostile does not.
struct BvhLimits {
    long max_joints = 10000;  // ROOT, JOINTs and End Sites together
    long max_depth = 1000;    // levels below ROOT: ROOT is 0, its children 1
};

class BvhReader {
public:
    // display_path is only used in error messages.
    BvhReader(ByteSource& source, std::string display_path, const BvhLimits& limits = {});
    ~BvhReader();

    // Parses HIERARCHY up to and including "Frame Time:". Call once, first.
    const Skeleton& read_header();
    const Skeleton& skeleton() const;
    const MotionHeader& motion() const;

    // Reads the next frame row into values (skeleton().channel_count doubles).
    // Returns false once every frame announced by "Frames:" has been read and
    // nothing but white space follows; throws BvhError on any mismatch.
    bool next_frame(double* values);

    // Line number of the last row read (1-based), for callers' messages.
    long line() const;

    // What was accepted with a warning so far, in the order found: a named
    // End Site while the header is read, an extra frame row once next_frame
    // has returned false.
    const std::vector<ClipWarning>& warnings() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace posesketch
