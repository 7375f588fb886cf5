#pragma once

#include <string>
#include <vector>

#include "absl/strings/string_view.h"
#include "server/dashboard_sessions.h"
#include "stitchlab/v1/sweep.pb.h"

// The dashboard's HTML pieces: escaping, the page frame, tables and progress bars.
namespace stitchlab::server::html {

// Text for an element or a quoted attribute: & < > " ' escaped.
std::string Escape(absl::string_view text);
// A URL query value, percent-encoded.
std::string UrlEncode(absl::string_view text);

// A whole page: the navigation (active: "sweeps", "workers", ...), the signed-in role with a
// sign-out form, `body` inside <main>, and the dashboard's script.
std::string Page(const std::string& title, const std::string& active, const std::string& body,
                 const DashboardSession* session);

// A stacked bar of succeeded (green), failed or cancelled (red) and running (yellow) jobs,
// updated live by the script when inside a data-events element.
std::string ProgressBar(const v1::SweepCounts& counts);
// "3 min 20 s", "-" for 0.
std::string Duration(double seconds);
// "2026-12-22 03:14:15 UTC".
std::string Time(int64_t unix_ms);

// A table; cells are HTML already (escape text before); `numeric[i]` right-aligns column i.
std::string Table(const std::vector<std::string>& headers,
                  const std::vector<std::vector<std::string>>& rows,
                  const std::vector<bool>& numeric = {}, const std::string& attributes = "");

// A hidden input with the session's CSRF token, for forms that change state.
std::string CsrfInput(const DashboardSession& session);

}  // namespace stitchlab::server::html
