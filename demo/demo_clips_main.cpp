// posesketch-demo-clips OUTDIR: writes the demo clips as BVH files, so that a
// database can be tried out without any motion-capture data of one's own.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include "base/version.h"
#include "bvh/bvh_writer.h"
#include "demo_motions.h"
#include "demo_rig.h"

namespace {

using namespace posesketch;
using namespace posesketch::demo;

int usage(std::FILE* out) {
    std::fprintf(out,
                 "usage: posesketch-demo-clips OUTDIR\n"
                 "       posesketch-demo-clips --version\n"
                 "Writes %zu short BVH clips of a simple human rig (Y up, facing +Z, 30 fps)\n"
                 "into OUTDIR, creating it if needed. Existing files of the same names are\n"
                 "replaced; the output is the same, byte for byte, on every run.\n",
                 demo_clips().size());
    return out == stdout ? 0 : 2;
}

void write_clip(const DemoClip& clip, const std::filesystem::path& path) {
    const Skeleton& skeleton = demo_rig().skeleton;
    const long frames = demo_frame_count(clip);
    // Written beside the target and renamed, so an interrupted run never
    // leaves a truncated clip under the real name.
    std::filesystem::path partial = path;
    partial += ".partial";
    {
        std::ofstream out(partial, std::ios::binary | std::ios::trunc);
        if (!out) throw std::runtime_error(partial.string() + ": cannot open for writing");
        write_bvh_header(out, skeleton, frames, kDemoFrameTime);
        for (long i = 0; i < frames; ++i) {
            const std::vector<double> row = pose_channels(clip.pose(i * kDemoFrameTime));
            write_bvh_frame(out, row.data(), static_cast<int>(row.size()));
        }
        out.flush();
        if (!out) throw std::runtime_error(partial.string() + ": write failed");
    }
    std::filesystem::rename(partial, path);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc == 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h"))
        return usage(stdout);
    if (argc == 2 && std::string(argv[1]) == "--version") {
        std::printf("posesketch-demo-clips %s\n", version());
        return 0;
    }
    if (argc != 2 || argv[1][0] == '\0') return usage(stderr);
    const std::filesystem::path outdir = argv[1];
    try {
        std::error_code ec;
        std::filesystem::create_directories(outdir, ec);
        if (!std::filesystem::is_directory(outdir))
            throw std::runtime_error(outdir.string() + ": cannot create directory" +
                                     (ec ? ": " + ec.message() : std::string()));
        for (const DemoClip& clip : demo_clips()) {
            const std::filesystem::path path = outdir / (std::string(clip.name) + ".bvh");
            write_clip(clip, path);
            std::printf("%-14s %4ld frames  %.1f s  %s\n", clip.name, demo_frame_count(clip),
                        clip.seconds, clip.description);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "posesketch-demo-clips: %s\n", e.what());
        return 1;
    }
    return 0;
}
