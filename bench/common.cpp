#include "common.hpp"

#include "io/preset.hpp"

#include <sys/resource.h>

#include <ctime>

namespace anthesis::bench {

Parameters default_flower(int petals, bool ga) {
    static const Parameters preset = io::load_preset("");
    Parameters p = preset;
    if (petals > 0) {
        p.petal.count = petals;
    }
    p.collision.enabled = ga;
    return p;
}

double max_rss_mb() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_maxrss) / 1024.0;  // KB on Linux
}

double thread_cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace anthesis::bench
