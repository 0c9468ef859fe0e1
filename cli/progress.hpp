#pragma once
// Progress of long commands, on stderr. It shows only when stderr is a terminal, or always with
// --progress; --quiet silences it. On a terminal one line is rewritten in place; elsewhere (a log
// file under --progress) each stage gets a line of its own when it ends, so logs stay readable.
// Nothing here touches stdout, which belongs to the command's result (--json).
#include <cstdio>
#include <string>

#include "isokit/metrics/timer.hpp"

namespace isokit::cli {

struct OutputOptions;

class Progress {
public:
    // Decides from the options and isatty(stderr) whether to show anything. `stream` is for tests.
    explicit Progress(const OutputOptions& options, std::FILE* stream = stderr);
    Progress(bool enabled, bool terminal, std::FILE* stream);
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    // Starts a named stage ("reading sample:torus"); the previous one, if any, ends.
    void stage(const std::string& name);
    // Ends the current stage, reporting its time.
    void end_stage();
    // Ends everything; on a terminal clears the line. Called by the destructor too.
    void finish();

    bool enabled() const { return enabled_; }

private:
    void draw();

    bool enabled_ = false;
    bool terminal_ = false;
    std::FILE* stream_ = nullptr;
    std::string stage_;
    bool active_ = false;  // a stage is running
    Timer stage_timer_;
    std::size_t drawn_width_ = 0;
};

}  // namespace isokit::cli
