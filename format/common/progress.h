#pragma once
// Progress for long work: a single self-overwriting line on stderr when stderr is a terminal,
// nothing otherwise (logs, CI and tests stay clean). Thread-safe; redraws at most 10 times a second.
#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

namespace cylacc {

class Progress {
public:
    explicit Progress(std::string label, bool enabled = stderr_is_terminal());
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    void update(double fraction);  // fraction of the work done, in [0, 1]
    void finish();                 // draws 100% and ends the line

    static bool stderr_is_terminal();

private:
    std::string label_;
    bool enabled_;
    bool finished_ = false;
    std::mutex mutex_;
    std::chrono::steady_clock::time_point last_draw_{};
    std::chrono::steady_clock::time_point start_;
};

}  // namespace cylacc
