#include "preprocess/bake/interrupt_cleanup.h"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <system_error>
#include <thread>

namespace cylacc {

std::vector<std::filesystem::path> own_temporaries(const std::filesystem::path& target) {
    std::vector<std::filesystem::path> found;
    const std::filesystem::path dir = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
    const std::string prefix = target.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-";
    std::error_code ec;
    for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
        if (it->path().filename().string().rfind(prefix, 0) == 0) found.push_back(it->path());
    return found;
}

void install_interrupt_cleanup(std::vector<std::filesystem::path> targets) {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGHUP);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    std::thread([set, targets = std::move(targets)] {
        int signal = 0;
        if (sigwait(&set, &signal) != 0) return;
        for (const auto& target : targets)
            for (const auto& temp : own_temporaries(target)) {
                std::error_code ignored;
                std::filesystem::remove(temp, ignored);
            }
        std::fprintf(stderr, "\ninterrupted (signal %d): no archive written\n", signal);
        std::fflush(stderr);
        ::_exit(128 + signal);
    }).detach();
}

}  // namespace cylacc
