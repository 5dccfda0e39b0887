#pragma once
// navigator report: the one self-contained HTML page (inline SVG, CSS and a few lines of script
// for pan and zoom; nothing fetched from the network).
#include <ostream>

#include "report_model.hpp"

namespace nav::cli {

void writeReportHtml(std::ostream& out, const ReportModel& m, const ReportOptions& opt);

}  // namespace nav::cli
