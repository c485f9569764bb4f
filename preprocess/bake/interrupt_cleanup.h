#pragma once
// Ctrl-C (SIGINT), SIGTERM and SIGHUP during a bake leave no partial file behind.
//
// Archives and exported surfaces are written through AtomicFile, as `<target>.tmp-<pid>-<n>`
// renamed onto the target at the end, so an interrupted write never damages the target; what is
// left to do on a signal is to remove the temporary. The signals are blocked in every thread
// (call this first in main, before any thread starts: threads inherit the mask) and received
// by one watcher thread with sigwait, so the clean-up runs as ordinary code, not in a signal
// handler: it removes every `<target>.tmp-<this pid>-*` beside each target and exits with
// 128 + the signal number, as a shell reports a killed process.
#include <filesystem>
#include <vector>

namespace cylacc {

void install_interrupt_cleanup(std::vector<std::filesystem::path> targets);

// The temporaries of this process beside `target`: what the clean-up removes.
std::vector<std::filesystem::path> own_temporaries(const std::filesystem::path& target);

}  // namespace cylacc
