#include "server/dashboard_html.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/time/time.h"

namespace stitchlab::server::html {

std::string Escape(absl::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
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
        out += c;
    }
  }
  return out;
}

std::string UrlEncode(absl::string_view text) {
  std::string out;
  for (unsigned char c : text) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
      out += static_cast<char>(c);
    } else {
      absl::StrAppendFormat(&out, "%%%02X", c);
    }
  }
  return out;
}

std::string Page(const std::string& title, const std::string& active, const std::string& body,
                 const DashboardSession* session) {
  auto link = [&](const char* href, const char* name, const char* key) {
    return absl::StrCat("<a href=\"", href, "\"", active == key ? " class=\"active\"" : "", ">",
                        name, "</a>");
  };
  std::string who;
  if (session != nullptr) {
    who = absl::StrCat("<span class=\"who\">signed in as ", RoleName(session->role),
                       " <form method=\"post\" action=\"/logout\">", CsrfInput(*session),
                       "<button>sign out</button></form></span>");
  }
  return absl::StrCat(
      "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>", Escape(title),
      " · stitchlab</title><link rel=\"stylesheet\" href=\"/static/dashboard.css\">"
      "</head><body><header><strong>stitchlab</strong>",
      session != nullptr
          ? absl::StrCat(link("/", "Sweeps", "sweeps"), link("/workers", "Workers", "workers"))
          : "",
      who, "</header><main>", body,
      "</main><script src=\"/static/dashboard.js\"></script></body></html>\n");
}

std::string ProgressBar(const v1::SweepCounts& c) {
  const double total = std::max(1, c.total());
  const double ok = 100 * c.succeeded() / total, bad = 100 * (c.failed() + c.cancelled()) / total;
  const double run = 100 * c.leased() / total;
  return absl::StrFormat(
      "<span class=\"bar\" data-bar><span class=\"ok\" style=\"left:0;width:%.2f%%\"></span>"
      "<span class=\"bad\" style=\"left:%.2f%%;width:%.2f%%\"></span>"
      "<span class=\"run\" style=\"left:%.2f%%;width:%.2f%%\"></span></span>",
      ok, ok, bad, ok + bad, run);
}

std::string Duration(double seconds) {
  if (!(seconds > 0) || !std::isfinite(seconds) || seconds > 1e9) return "-";
  const int64_t s = static_cast<int64_t>(std::lround(seconds));
  if (s < 60) return absl::StrCat(s, " s");
  if (s < 3600) return absl::StrCat(s / 60, " min ", s % 60, " s");
  return absl::StrCat(s / 3600, " h ", (s % 3600) / 60, " min");
}

std::string Time(int64_t unix_ms) {
  if (unix_ms <= 0) return "-";
  return absl::FormatTime("%Y-%m-%d %H:%M:%S UTC", absl::FromUnixMillis(unix_ms),
                          absl::UTCTimeZone());
}

std::string Table(const std::vector<std::string>& headers,
                  const std::vector<std::vector<std::string>>& rows,
                  const std::vector<bool>& numeric, const std::string& attributes) {
  std::string out =
      absl::StrCat("<table", attributes.empty() ? "" : " ", attributes, "><thead><tr>");
  for (const std::string& h : headers) absl::StrAppend(&out, "<th>", h, "</th>");
  absl::StrAppend(&out, "</tr></thead><tbody>");
  for (const auto& row : rows) {
    absl::StrAppend(&out, "<tr>");
    for (size_t i = 0; i < row.size(); ++i) {
      const bool num = i < numeric.size() && numeric[i];
      absl::StrAppend(&out, num ? "<td class=\"num\">" : "<td>", row[i], "</td>");
    }
    absl::StrAppend(&out, "</tr>");
  }
  return out + "</tbody></table>";
}

std::string CsrfInput(const DashboardSession& session) {
  return absl::StrCat("<input type=\"hidden\" name=\"csrf\" value=\"", session.csrf, "\">");
}

}  // namespace stitchlab::server::html
