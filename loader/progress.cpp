#include "progress.h"

#include <string>

namespace posesketch {

namespace {

constexpr auto kRedrawInterval = std::chrono::milliseconds(100);
constexpr int kBarWidth = 24;

}  // namespace

Progress::Progress(std::FILE* out, bool enabled, long total_files)
    : out_(out), enabled_(enabled), total_files_(total_files), start_(std::chrono::steady_clock::now()) {}

void Progress::update(long files_done, long frames) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (drawn_ && now - last_ < kRedrawInterval) return;
    last_ = now;
    draw(files_done, frames);
}

void Progress::draw(long files_done, long frames) {
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const int filled = total_files_ > 0 ? static_cast<int>(kBarWidth * files_done / total_files_) : 0;
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.append(static_cast<std::size_t>(kBarWidth - filled), '.');
    // \r and erase-to-end-of-line redraw over the previous text.
    std::fprintf(out_, "\r\x1b[K[%s] %ld/%ld files, %ld frames, %.0f frames/s", bar.c_str(), files_done,
                 total_files_, frames, seconds > 0 ? frames / seconds : 0.0);
    std::fflush(out_);
    drawn_ = true;
}

void Progress::clear() {
    if (!enabled_ || !drawn_) return;
    std::fputs("\r\x1b[K", out_);
    std::fflush(out_);
    drawn_ = false;
}

void Progress::finish() {
    clear();
    enabled_ = false;
}

}  // namespace posesketch
