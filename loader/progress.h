// The progress line on a terminal: files done of total, frames, frames/s,
// redrawn in place at most a few times a second. Does nothing when disabled
// (stderr is not a terminal, or --quiet).
#pragma once

#include <chrono>
#include <cstdio>

namespace posesketch {

class Progress {
public:
    Progress(std::FILE* out, bool enabled, long total_files);
    // Redraws if enough time has passed since the last drawing.
    void update(long files_done, long frames);
    // Erases the line, so that a message can be printed; the next update draws again.
    void clear();
    // Erases the line for good.
    void finish();

private:
    void draw(long files_done, long frames);

    std::FILE* out_;
    bool enabled_;
    long total_files_;
    bool drawn_ = false;
    std::chrono::steady_clock::time_point start_;
    std::chrono::steady_clock::time_point last_;
};

}  // namespace posesketch
