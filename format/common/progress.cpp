#include "format/common/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace cylacc {

Progress::Progress(std::string label, bool enabled)
    : label_(std::move(label)), enabled_(enabled), start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() {
    if (enabled_ && !finished_) std::fputs("\n", stderr);
}

bool Progress::stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

void Progress::update(double fraction) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    std::lock_guard lock(mutex_);
    if (finished_ || now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    const double seconds = std::chrono::duration<double>(now - start_).count();
    std::fprintf(stderr, "\r%s %5.1f%%  %.1fs", label_.c_str(), 100.0 * std::clamp(fraction, 0.0, 1.0), seconds);
    std::fflush(stderr);
}

void Progress::finish() {
    if (!enabled_) return;
    std::lock_guard lock(mutex_);
    if (finished_) return;
    finished_ = true;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::fprintf(stderr, "\r%s 100.0%%  %.1fs\n", label_.c_str(), seconds);
}

}  // namespace cylacc
