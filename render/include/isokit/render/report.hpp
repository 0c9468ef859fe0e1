#pragma once
// The comparison report: one plain HTML page (inline CSS, no scripts, no network resources) that
// shows images and tables written beside it.
#include <string>
#include <string_view>
#include <vector>

namespace isokit::render {

struct ReportFigure {
    std::string src;  // path relative to the page
    std::string caption;
    int width = 0;  // display width in CSS pixels; 0: natural size, capped at the page width
};

struct ReportTable {
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;
};

struct ReportSection {
    std::string heading;
    std::vector<std::string> paragraphs;
    std::vector<ReportFigure> figures;
    std::vector<ReportTable> tables;
    std::vector<std::pair<std::string, std::string>> links;  // (href, text)
};

struct Report {
    std::string title;
    std::vector<std::string> intro;
    std::vector<ReportSection> sections;
};

// `text` with & < > " ' replaced by entities: safe as HTML/SVG/XML text and inside attributes
// quoted either way. The report and the command's SVG plots use it for every piece of text.
std::string escape_markup(std::string_view text);

// The HTML text; every piece of text is escaped.
std::string report_html(const Report& report);
// Writes it through AtomicFile.
void write_report(const Report& report, const std::string& path);

}  // namespace isokit::render
