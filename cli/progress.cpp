#include "progress.hpp"

#include <unistd.h>

#include <algorithm>

#include "options.hpp"

namespace isokit::cli {

Progress::Progress(const OutputOptions& options, std::FILE* stream)
    : Progress(!options.quiet && (options.progress || isatty(fileno(stream)) == 1), isatty(fileno(stream)) == 1,
               stream) {}

Progress::Progress(bool enabled, bool terminal, std::FILE* stream)
    : enabled_(enabled), terminal_(terminal), stream_(stream) {}

Progress::~Progress() { finish(); }

void Progress::stage(const std::string& name) {
    end_stage();
    stage_ = name;
    active_ = true;
    stage_timer_.reset();
    draw();
}

void Progress::end_stage() {
    if (!active_) return;
    active_ = false;
    if (!enabled_) return;
    const double s = stage_timer_.seconds();
    if (terminal_) {
        // A terminal shows one line: the finished stage stays until the next one overwrites it.
        char seconds[32];
        std::snprintf(seconds, sizeof seconds, "%.2f", s);
        const std::string line = "isokit: " + stage_ + " done (" + seconds + " s)";
        std::fprintf(stream_, "\r%-*s", static_cast<int>(drawn_width_), line.c_str());
        drawn_width_ = std::max(drawn_width_, line.size());
    } else {
        std::fprintf(stream_, "isokit: %s: %.3f s\n", stage_.c_str(), s);
    }
    std::fflush(stream_);
}

void Progress::finish() {
    end_stage();
    if (enabled_ && terminal_ && drawn_width_ > 0) {
        std::fprintf(stream_, "\r%*s\r", static_cast<int>(drawn_width_), "");
        std::fflush(stream_);
        drawn_width_ = 0;
    }
}

void Progress::draw() {
    if (!enabled_ || !terminal_) return;
    const std::string line = "isokit: " + stage_ + " ...";
    std::fprintf(stream_, "\r%-*s", static_cast<int>(drawn_width_), line.c_str());
    drawn_width_ = std::max(drawn_width_, line.size());
    std::fflush(stream_);
}

}  // namespace isokit::cli
