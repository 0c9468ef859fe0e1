#include "isokit/render/report.hpp"

#include "isokit/atomic_file.hpp"

namespace isokit::render {

std::string escape_markup(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (char ch : text) {
        switch (ch) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&#39;";
                break;
            default:
                out += ch;
        }
    }
    return out;
}

std::string report_html(const Report& r) {
    std::string h;
    h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
    h += "<title>" + escape_markup(r.title) + "</title>\n";
    h += "<style>\n"
         "body{font-family:'DejaVu Sans',sans-serif;max-width:1400px;margin:2em auto;padding:0 1em;color:#222}\n"
         "h1{font-size:1.6em}h2{font-size:1.25em;margin-top:2em;border-bottom:1px solid #ccc}\n"
         "figure{display:inline-block;margin:0 1em 1em 0;vertical-align:top}\n"
         "img{max-width:100%;height:auto;border:1px solid #ddd}\n"
         "figcaption{font-size:.9em;color:#555;margin-top:.3em}\n"
         "table{border-collapse:collapse;margin:1em 0}th,td{border:1px solid #ccc;padding:.3em .7em;text-align:right}\n"
         "th{background:#f3f3f3}td:first-child,th:first-child{text-align:left}\n"
         "</style>\n</head>\n<body>\n";
    h += "<h1>" + escape_markup(r.title) + "</h1>\n";
    for (const std::string& p : r.intro) h += "<p>" + escape_markup(p) + "</p>\n";
    for (const ReportSection& s : r.sections) {
        h += "<section>\n<h2>" + escape_markup(s.heading) + "</h2>\n";
        for (const std::string& p : s.paragraphs) h += "<p>" + escape_markup(p) + "</p>\n";
        for (const ReportTable& t : s.tables) {
            h += "<table>\n<tr>";
            for (const std::string& c : t.header) h += "<th>" + escape_markup(c) + "</th>";
            h += "</tr>\n";
            for (const auto& row : t.rows) {
                h += "<tr>";
                for (const std::string& c : row) h += "<td>" + escape_markup(c) + "</td>";
                h += "</tr>\n";
            }
            h += "</table>\n";
        }
        for (const ReportFigure& f : s.figures) {
            h += "<figure><a href=\"" + escape_markup(f.src) + "\"><img src=\"" + escape_markup(f.src) + "\" alt=\"" +
                 escape_markup(f.caption) + "\"";
            if (f.width > 0) h += " width=\"" + std::to_string(f.width) + "\"";
            h += "></a>";
            if (!f.caption.empty()) h += "<figcaption>" + escape_markup(f.caption) + "</figcaption>";
            h += "</figure>\n";
        }
        if (!s.links.empty()) {
            h += "<ul>\n";
            for (const auto& [href, text] : s.links)
                h += "<li><a href=\"" + escape_markup(href) + "\">" + escape_markup(text) + "</a></li>\n";
            h += "</ul>\n";
        }
        h += "</section>\n";
    }
    h += "</body>\n</html>\n";
    return h;
}

void write_report(const Report& report, const std::string& path) { write_file_atomically(path, report_html(report)); }

}  // namespace isokit::render
