#include "server/dashboard_pages.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "google/protobuf/util/json_util.h"
#include "proto/names.h"
#include "results/result_filter.h"
#include "results/table.h"
#include "server/dashboard_html.h"

namespace stitchlab::server {
namespace {

using html::Escape;

std::string SweepState(const v1::Sweep& s) {
  return s.cancelled() ? "cancelled" : s.done() ? "done" : "running";
}

std::string StateCell(v1::JobState state) {
  const std::string name = StateName(state);
  return absl::StrCat("<span class=\"state-", name, "\">", name, "</span>");
}

std::string JobLink(const std::string& id) {
  return absl::StrCat("<a href=\"/jobs/", id, "\">", id.substr(0, 12), "</a>");
}

std::string SweepCountsJson(const v1::Sweep& s, double eta) {
  const v1::SweepCounts& c = s.counts();
  return absl::StrCat("{\"id\":", s.id(), ",\"name\":", JsonQuote(s.name()),
                      ",\"total\":", c.total(), ",\"succeeded\":", c.succeeded(),
                      ",\"failed\":", c.failed(), ",\"cancelled\":", c.cancelled(),
                      ",\"running\":", c.leased(), ",\"waiting\":", c.ready() + c.pending(),
                      ",\"eta\":", JsonQuote(html::Duration(eta)),
                      ",\"state\":", JsonQuote(SweepState(s)),
                      ",\"created\":", JsonQuote(html::Time(s.created_unix_ms())), "}");
}

// The result table's page: the CLI's columns (trial, stage, job, state, the parameters, the
// values) and cells, sortable by header links that keep the filter.
std::string ResultTable(const std::string& sweep, const std::vector<const v1::ResultRow*>& rows,
                        const ResultQuery& query) {
  ResultColumns known;
  for (const v1::ResultRow* row : rows) known.Add(*row);
  const std::vector<std::string> columns = known.Names();
  const int pages = std::max<int>(1, (rows.size() + query.page_size - 1) / query.page_size);
  const int page = std::clamp(query.page, 1, pages);
  auto url = [&](const std::string& sort, bool descending, int to_page) {
    return absl::StrCat("/sweeps/", sweep, "?filter=", html::UrlEncode(query.filter),
                        "&sort=", html::UrlEncode(sort), descending ? "&desc=1" : "",
                        "&page=", to_page);
  };
  std::vector<std::string> headers;
  std::vector<bool> numeric;
  for (const std::string& c : columns) {
    const bool sorted = c == query.sort;
    headers.push_back(absl::StrCat("<a href=\"", Escape(url(c, sorted && !query.descending, 1)),
                                   "\">", Escape(c), sorted ? (query.descending ? " ▼" : " ▲") : "",
                                   "</a>"));
    numeric.push_back(known.IsValue(c) || c == "trial");
  }
  std::vector<std::vector<std::string>> cells;
  const size_t first = static_cast<size_t>(page - 1) * query.page_size;
  for (size_t r = first; r < rows.size() && r < first + query.page_size; ++r) {
    std::vector<std::string> row;
    for (const std::string& c : columns) {
      const std::string text = Lookup(*rows[r], c).value_or("");
      if (c == "job") {
        row.push_back(JobLink(text));
      } else if (c == "state") {
        row.push_back(StateCell(rows[r]->state()));
      } else {
        row.push_back(Escape(text));
      }
    }
    cells.push_back(std::move(row));
  }
  std::string out = absl::StrCat(
      "<form class=\"filter\" method=\"get\" action=\"/sweeps/", sweep, "\">",
      "<input type=\"text\" name=\"filter\" id=\"filter\" value=\"", Escape(query.filter),
      "\" placeholder=\"train.model.architecture == eqnet, novelty_rate > 0.5\">",
      "<input type=\"hidden\" name=\"sort\" value=\"", Escape(query.sort), "\">",
      query.descending ? "<input type=\"hidden\" name=\"desc\" value=\"1\">" : "",
      " <button>filter</button></form>", "<p class=\"muted\" id=\"result-count\" data-rows=\"",
      rows.size(), "\">", rows.size(), " rows; page ", page, " of ", pages, "</p>");
  absl::StrAppend(&out, "<div class=\"scroll\">",
                  html::Table(headers, cells, numeric, "id=\"results\""), "</div>");
  if (pages > 1) {
    absl::StrAppend(&out, "<p>");
    if (page > 1) {
      absl::StrAppend(&out, "<a href=\"", Escape(url(query.sort, query.descending, page - 1)),
                      "\">← previous</a> ");
    }
    if (page < pages) {
      absl::StrAppend(&out, "<a href=\"", Escape(url(query.sort, query.descending, page + 1)),
                      "\" id=\"next-page\">next →</a>");
    }
    absl::StrAppend(&out, "</p>");
  }
  return out;
}

}  // namespace

std::string LoginPage(const std::string& error) {
  return html::Page(
      "Sign in", "",
      absl::StrCat("<form class=\"login\" method=\"post\" action=\"/login\"><h1>Sign in</h1>"
                   "<p>A token of role user or admin from the coordinator's tokens file.</p>",
                   error.empty() ? ""
                                 : absl::StrCat("<p class=\"error\" id=\"login-error\">",
                                                Escape(error), "</p>"),
                   "<input type=\"password\" name=\"token\" id=\"token\" autofocus>"
                   "<button id=\"sign-in\">sign in</button></form>"),
      nullptr);
}

std::string SweepsPage(const PageContext& context, const DashboardCache::SweepList& list) {
  const v1::ListSweepsResponse* sweeps = &list.sweeps;
  std::string body =
      "<table id=\"sweeps\" data-events=\"/events/sweeps\" data-sweep-rows>"
      "<thead><tr><th>id</th><th>name</th><th>progress</th><th>succeeded</th>"
      "<th>failed</th><th>running</th><th>waiting</th><th>ETA</th><th>state</th>"
      "<th>created</th></tr></thead><tbody>";
  for (int i = 0; i < sweeps->sweeps_size(); ++i) {
    const v1::Sweep& s = sweeps->sweeps(i);
    const v1::SweepCounts& c = s.counts();
    const double eta = list.etas[i];
    absl::StrAppend(&body, "<tr data-sweep=\"", s.id(), "\"><td class=\"num\">", s.id(),
                    "</td><td><a href=\"/sweeps/", s.id(), "\">", Escape(s.name()), "</a></td><td>",
                    html::ProgressBar(c), "</td><td class=\"num\"><span data-field=\"succeeded\">",
                    c.succeeded(), "</span>/<span data-field=\"total\">", c.total(),
                    "</span></td><td class=\"num\" data-field=\"failed\">", c.failed(),
                    "</td><td class=\"num\" data-field=\"running\">", c.leased(),
                    "</td><td class=\"num\" data-field=\"waiting\">", c.ready() + c.pending(),
                    "</td><td data-field=\"eta\">", html::Duration(eta),
                    "</td><td data-field=\"state\">", SweepState(s),
                    "</td><td data-field=\"created\">", html::Time(s.created_unix_ms()),
                    "</td></tr>");
  }
  absl::StrAppend(&body, "</tbody></table>");
  if (sweeps->sweeps().empty()) {
    absl::StrAppend(&body,
                    "<p class=\"muted\">No sweeps yet: <code>stitchlab sweep submit "
                    "FILE</code>.</p>");
  }
  return html::Page("Sweeps", "sweeps", "<h1>Sweeps</h1>" + body, context.session);
}

absl::StatusOr<std::string> SweepPage(const PageContext& context,
                                      const DashboardCache::Sweep& sweep,
                                      const std::vector<int>& order, const ResultQuery& query,
                                      const std::string& groups_html) {
  absl::StatusOr<ResultFilter> filter = ResultFilter::Parse(query.filter);
  if (!filter.ok()) return filter.status();
  std::vector<const v1::ResultRow*> rows;
  rows.reserve(order.size());
  const bool all = query.filter.empty();
  for (int i : order) {
    const v1::ResultRow& row = sweep.results->rows[i];
    if (all || filter->Matches(row)) rows.push_back(&row);
  }
  const v1::SweepStatus* status = &sweep.status;
  const v1::Sweep& s = status->sweep();
  const std::string id = absl::StrCat(s.id());
  std::string body = absl::StrCat(
      "<h1>Sweep ", id, ": ", Escape(s.name()),
      "</h1><div id=\"progress\" data-events=\"/events/"
      "sweeps/",
      id, "\">", html::ProgressBar(s.counts()), " <span data-field=\"succeeded\">",
      s.counts().succeeded(), "</span>/<span data-field=\"total\">", s.counts().total(),
      "</span> succeeded, <span data-field=\"failed\">", s.counts().failed(),
      "</span> failed, <span data-field=\"running\">", s.counts().leased(),
      "</span> running, <span data-field=\"waiting\">", s.counts().ready() + s.counts().pending(),
      "</span> waiting; ETA <span data-field=\"eta\">", html::Duration(status->eta_seconds()),
      "</span></div>");
  if (sweep.results == nullptr) {
    absl::StrAppend(&body,
                    "<p class=\"muted\" id=\"computing\">Reading this sweep's results and "
                    "drawing its figures; the page reloads when they are ready.</p>");
    return html::Page(s.name(), "sweeps", body, context.session);
  }
  if (sweep.stale) {
    absl::StrAppend(&body,
                    "<p class=\"muted\" id=\"stale\">The results and figures below are of an "
                    "earlier state (succeeded/failed/cancelled ",
                    Escape(sweep.results->finished),
                    "); newer ones are being computed: reload in a moment.</p>");
  }
  absl::StrAppend(&body, groups_html, "<h2>Results</h2>", ResultTable(id, rows, query));
  return html::Page(s.name(), "sweeps", body, context.session);
}

absl::StatusOr<std::string> JobPage(const PageContext& context, const std::string& job_id) {
  absl::StatusOr<v1::DescribeJobResponse> described = context.catalog->Describe(job_id);
  if (!described.ok()) return described.status();
  const v1::Job& job = described->job();
  const v1::Progress& p = job.progress();
  std::string body = absl::StrCat(
      "<h1>", KindName(job.kind()), " job <code>", job.id(), "</code></h1>",
      "<div id=\"job\" data-events=\"/events/jobs/", job.id(),
      "\"><p>state <strong data-field="
      "\"state\">",
      StateName(job.state()), "</strong>, attempt ", job.attempt(), " of ", job.max_attempts(),
      "; step <span data-field=\"step\">", p.step(), "</span>/<span data-field=\"total_steps\">",
      p.total_steps(), "</span>, loss <span data-field=\"loss\">", FormatNumber(p.loss()),
      "</span>, ETA <span data-field=\"eta\">", html::Duration(p.eta_seconds()), "</span></p>");
  if (!job.error().empty()) {
    absl::StrAppend(&body, "<p class=\"error\">", Escape(job.error()), "</p>");
  }
  if (context.session->role == Role::kAdmin) {
    for (const char* verb : {"cancel", "retry"}) {
      absl::StrAppend(&body, "<form method=\"post\" action=\"/jobs/", job.id(), "/", verb,
                      "\" style=\"display:inline\">", html::CsrfInput(*context.session),
                      "<button id=\"", verb, "\">", verb, "</button></form> ");
    }
  }
  bool has_loss = false;
  for (const std::string& key : described->metric_keys()) has_loss = has_loss || key == "loss";
  if (has_loss) {
    absl::StrAppend(&body,
                    "<div class=\"figures\"><img id=\"loss\" alt=\"loss curve\" src=\"/jobs/",
                    job.id(), "/loss.png?step=", p.step(), "\" data-reload=\"/jobs/", job.id(),
                    "/loss.png\" data-step=\"", p.step(), "\"></div>");
  }
  absl::StrAppend(&body, "</div>");
  if (!described->result().values().empty()) {
    std::vector<std::vector<std::string>> rows;
    for (const auto& [k, v] : described->result().values()) {
      rows.push_back({Escape(k), FormatNumber(v)});
    }
    std::sort(rows.begin(), rows.end());
    absl::StrAppend(&body, "<h2>Result</h2>", html::Table({"value", ""}, rows, {false, true}));
  }
  std::vector<std::vector<std::string>> outputs;
  std::string images;
  for (const auto& [name, digest] : job.outputs()) {
    outputs.push_back(
        {Escape(name), absl::StrCat("<a href=\"/blobs/", digest, "?name=", html::UrlEncode(name),
                                    "\">", digest.substr(0, 16), "…</a>")});
    if (name.size() > 4 && name.substr(name.size() - 4) == "_png") {
      absl::StrAppend(&images, "<img alt=\"", Escape(name), "\" src=\"/blobs/", digest, "\">");
    }
  }
  if (!job.latest_checkpoint().empty()) {
    outputs.push_back(
        {"latest checkpoint", absl::StrCat("<a href=\"/blobs/", job.latest_checkpoint(), "\">",
                                           job.latest_checkpoint().substr(0, 16), "…</a>")});
  }
  if (!outputs.empty()) {
    absl::StrAppend(&body, "<h2>Outputs</h2>", html::Table({"output", "blob"}, outputs));
  }
  if (!images.empty()) absl::StrAppend(&body, "<div class=\"figures\">", images, "</div>");
  std::vector<std::vector<std::string>> events;
  for (const v1::JobEvent& e : described->events()) {
    events.push_back({html::Time(e.unix_ms()), StateName(e.from_state()), StateCell(e.to_state()),
                      absl::StrCat(e.attempt()), Escape(e.detail())});
  }
  absl::StrAppend(&body, "<h2>Attempts and events</h2>",
                  html::Table({"time", "from", "to", "attempt", "detail"}, events));
  std::string spec;
  google::protobuf::util::JsonPrintOptions json;
  json.add_whitespace = true;
  json.preserve_proto_field_names = true;
  (void)google::protobuf::util::MessageToJsonString(job.spec(), &spec, json);
  absl::StrAppend(&body, "<h2>Spec</h2><pre>", Escape(spec), "</pre>");
  return html::Page(absl::StrCat(KindName(job.kind()), " ", job.id().substr(0, 8)), "sweeps", body,
                    context.session);
}

absl::StatusOr<std::string> WorkersPage(const PageContext& context) {
  absl::StatusOr<v1::ListWorkersResponse> workers = context.catalog->Workers();
  if (!workers.ok()) return workers.status();
  std::vector<std::vector<std::string>> rows;
  for (const v1::WorkerInfo& w : workers->workers()) {
    const bool live = context.now_ms - w.last_seen_unix_ms() <= context.lease_ms;
    rows.push_back({Escape(w.id()), Escape(w.name()), Escape(w.host()), absl::StrCat(w.threads()),
                    live ? "<span class=\"state-succeeded\">live</span>"
                         : "<span class=\"muted\">stale</span>",
                    w.current_job().empty() ? "-" : JobLink(w.current_job()),
                    absl::StrCat(w.jobs_done()), html::Time(w.last_seen_unix_ms())});
  }
  return html::Page(
      "Workers", "workers",
      "<h1>Workers</h1>" +
          html::Table(
              {"id", "name", "host", "threads", "state", "current job", "jobs done", "last seen"},
              rows, {false, false, false, true, false, false, true, false}, "id=\"workers\""),
      context.session);
}

std::string SweepsEvent(const v1::ListSweepsResponse& sweeps, const std::vector<double>& etas) {
  std::vector<std::string> items;
  for (int i = 0; i < sweeps.sweeps_size(); ++i) {
    items.push_back(
        SweepCountsJson(sweeps.sweeps(i), i < static_cast<int>(etas.size()) ? etas[i] : 0));
  }
  return absl::StrCat("{\"sweeps\":[", absl::StrJoin(items, ","), "]}");
}

std::string SweepEvent(const v1::SweepStatus& status) {
  return SweepCountsJson(status.sweep(), status.eta_seconds());
}

std::string JobEvent(const v1::Job& job) {
  const v1::Progress& p = job.progress();
  return absl::StrCat("{\"state\":", JsonQuote(StateName(job.state())), ",\"step\":", p.step(),
                      ",\"total_steps\":", p.total_steps(),
                      ",\"loss\":", JsonQuote(FormatNumber(p.loss())),
                      ",\"eta\":", JsonQuote(html::Duration(p.eta_seconds())), "}");
}

}  // namespace stitchlab::server
