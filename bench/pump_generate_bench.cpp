// Generation time of the synthetic pump parts.
//
//   pump_generate_bench [--part diffuser|inlet|rotor] [--scale S] [--threads N] [--frame]
//
// Builds each part (geometry and the fields' per-vertex state) and prints cells, vertices and
// wall time; --frame also times one frame of each field. The baseline, measured in the same
// run, is a plain pass that writes as many bytes as the mesh holds, so the ratio says how far
// generation is from memory speed. The peak RSS printed is the process's right after the build
// (one part per run, e.g. with --part, gives each part's own); `/usr/bin/time -v` agrees.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <sys/resource.h>
#include <sys/utsname.h>
#include <thread>
#include <vector>

#include "bench/bench_options.h"
#include "preprocess/synthetic/synthetic_pump.h"

namespace {

using namespace cylacc;

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double peak_rss_mib() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

struct Options : bench::PumpRun {
    bool time_frame = false;

    Options() = default;
    explicit Options(const ParsedArgs& args) : PumpRun(args), time_frame(args.has("--frame")) {}
};

const ToolSpec kPumpGenerateBench = bench::pump_program(
    "pump_generate_bench", "generation time of the synthetic pump's parts",
    {option::flag("--frame", "Also time one frame of each field.")}, bench::parts_option().with_alias("--part"));

int run(const Options& opt) {
    const std::vector<PumpPart>& parts = opt.parts;
    PumpConfig config;
    config.scale = opt.scale;
    config.threads = opt.threads;
    const bool time_frame = opt.time_frame;
    utsname machine{};
    uname(&machine);
    std::printf("machine: %s %s, %u hardware threads; scale %g, threads %u (0 = all)\n", machine.sysname,
                machine.machine, std::thread::hardware_concurrency(), config.scale, config.threads);

    double total = 0;
    for (PumpPart part : parts) {
        const auto t0 = std::chrono::steady_clock::now();
        const HexMesh mesh = make_pump_part(part, config);
        const double build = seconds_since(t0);
        const double rss = peak_rss_mib();  // before the baseline's buffer adds to it
        total += build;

        const std::size_t bytes = mesh.vertices.size() * sizeof(Vec3d) + mesh.hexes.size() * sizeof(Hex);
        const auto t1 = std::chrono::steady_clock::now();
        std::vector<unsigned char> plain(bytes);
        std::memset(plain.data(), 1, bytes);
        const double baseline = seconds_since(t1);

        std::printf("%-8s %9zu cells %9zu vertices  build %7.3f s  (%.1f× a %zu MiB memset of %.4f s)  peak RSS %.0f MiB\n",
                    std::string(pump_part_name(part)).c_str(), mesh.hexes.size(), mesh.vertices.size(), build,
                    build / baseline, bytes >> 20, baseline, rss);
        if (time_frame)
            for (const Field& f : mesh.fields) {
                const auto t2 = std::chrono::steady_clock::now();
                const auto values = f.frame(f.frame_count / 2, mesh.vertices.size());
                std::printf("         field %-8s frame %zu: %.3f s (first value %g)\n", f.name.c_str(),
                            f.frame_count / 2, seconds_since(t2), static_cast<double>(values.front()));
            }
    }
    std::printf("total build %.3f s\n", total);
    return 0;
}

}  // namespace

int main(int argc, char** argv) { return cylacc::bench::run_program(kPumpGenerateBench, argc, argv, run); }
