// anthesis-fuzz-regress DIR: the fuzz targets' regression test (ctest fuzz_regress). Runs
// every file of DIR/corpus/<target>/ (the committed seeds) and DIR/crashes/<target>/ (the
// inputs that once crashed, kept after their fix) through its target, built here with the
// project's compiler and, in the sanitizer suite, under ASan+UBSan.
//
// Fails (exit 1) when an input makes its target throw anything but the PresetError that
// bad input gives (a Finding, an nlohmann::json error, ...), or when a corpus folder has
// no input; a crash or a sanitizer report ends the run with the file named just above it.
#include "io/atomic_file.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" int anthesis_fuzz_preset(const std::uint8_t* data, std::size_t size);
extern "C" int anthesis_fuzz_scene(const std::uint8_t* data, std::size_t size);
extern "C" int anthesis_fuzz_set(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;

using Entry = int (*)(const std::uint8_t*, std::size_t);

struct Target {
    const char* name;
    Entry entry;
};

// Runs one input; returns an empty string, or what went wrong.
std::string run_one(Entry entry, const std::string& bytes) {
    try {
        entry(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
        return {};
    } catch (const std::exception& e) {
        return std::string("uncaught exception: ") + e.what();
    } catch (...) {
        return "uncaught exception of a type not derived from std::exception";
    }
}

// The files of `folder` (none if it does not exist), sorted, dot-files left out.
std::vector<fs::path> inputs_in(const fs::path& folder) {
    std::vector<fs::path> files;
    if (fs::is_directory(folder)) {
        for (const fs::directory_entry& e : fs::directory_iterator(folder)) {
            if (e.is_regular_file() && e.path().filename().string().front() != '.') {
                files.push_back(e.path());
            }
        }
    }
    std::sort(files.begin(), files.end());
    return files;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s DIR (the folder holding corpus/ and crashes/)\n", argv[0]);
        return 2;
    }
    // The runner itself: an input that throws something else must count as a failure.
    const Entry throws = [](const std::uint8_t*, std::size_t) -> int {
        throw std::logic_error("self-check");
    };
    if (run_one(throws, "").empty()) {
        std::fprintf(stderr, "fuzz-regress: the self-check's exception went unnoticed\n");
        return 1;
    }

    const fs::path dir = argv[1];
    const Target targets[] = {{"fuzz_preset", anthesis_fuzz_preset},
                              {"fuzz_scene", anthesis_fuzz_scene},
                              {"fuzz_set", anthesis_fuzz_set}};
    int failures = 0;
    std::size_t total = 0;
    for (const Target& t : targets) {
        const std::vector<fs::path> corpus = inputs_in(dir / "corpus" / t.name);
        const std::vector<fs::path> crashes = inputs_in(dir / "crashes" / t.name);
        if (corpus.empty()) {
            std::fprintf(stderr, "fuzz-regress: %s: no seed inputs in %s\n", t.name,
                         (dir / "corpus" / t.name).c_str());
            ++failures;
        }
        for (const std::vector<fs::path>* files : {&corpus, &crashes}) {
            for (const fs::path& file : *files) {
                std::printf("%s %s\n", t.name, file.lexically_relative(dir).c_str());
                std::fflush(stdout);  // named before it runs, in case it crashes
                const std::string error = run_one(t.entry, anthesis::io::read_file(file.string()));
                if (!error.empty()) {
                    std::fprintf(stderr, "fuzz-regress: FAILED %s on %s: %s\n", t.name,
                                 file.c_str(), error.c_str());
                    ++failures;
                }
                ++total;
            }
        }
        std::printf("fuzz-regress: %s: %zu seeds, %zu past crashes\n", t.name, corpus.size(),
                    crashes.size());
    }
    std::printf("fuzz-regress: %zu inputs, %d failed\n", total, failures);
    return failures == 0 ? 0 : 1;
}
