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
    fraction_ = -1;
    active_ = true;
    stage_timer_.reset();
    last_draw_ = -1;
    draw(true);
}

void Progress::update(double fraction) {
    if (!active_) return;
    fraction_ = std::clamp(fraction, 0.0, 1.0);
    draw(false);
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

void Progress::draw(bool force) {
    if (!enabled_ || !terminal_) return;
    const double now = stage_timer_.seconds();
    if (!force && last_draw_ >= 0 && now - last_draw_ < 0.1) return;
    last_draw_ = now;
    std::string line = "isokit: " + stage_ + " ...";
    if (fraction_ >= 0) line += " " + std::to_string(static_cast<int>(fraction_ * 100 + 0.5)) + "%";
    std::fprintf(stream_, "\r%-*s", static_cast<int>(drawn_width_), line.c_str());
    drawn_width_ = std::max(drawn_width_, line.size());
    std::fflush(stream_);
}

}  // namespace isokit::cli
