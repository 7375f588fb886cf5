#include "server/dashboard.h"

#include <chrono>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "httplib.h"
#include "results/result_filter.h"
#include "server/blob_transfer.h"
#include "server/dashboard_assets.h"
#include "server/dashboard_html.h"
#include "server/dashboard_pages.h"
#include "server/http_listen.h"
#include "spdlog/spdlog.h"

namespace stitchlab::server {
namespace {

constexpr char kCookie[] = "stitchlab_session";

std::string CookieValue(const httplib::Request& request, const std::string& name) {
  for (absl::string_view part : absl::StrSplit(request.get_header_value("Cookie"), ';')) {
    part = absl::StripAsciiWhitespace(part);
    if (absl::ConsumePrefix(&part, name + "=")) return std::string(part);
  }
  return "";
}

int HttpStatus(absl::StatusCode code) {
  switch (code) {
    case absl::StatusCode::kInvalidArgument:
    case absl::StatusCode::kFailedPrecondition:
      return 400;
    case absl::StatusCode::kUnauthenticated:
      return 401;
    case absl::StatusCode::kPermissionDenied:
      return 403;
    case absl::StatusCode::kNotFound:
      return 404;
    default:
      return 500;
  }
}

void Fail(httplib::Response& response, const absl::Status& status,
          const DashboardSession* session) {
  response.status = HttpStatus(status.code());
  response.set_content(html::Page("Error", "",
                                  absl::StrCat("<h1>", response.status,
                                               "</h1><p class=\"error\" "
                                               "id=\"error\">",
                                               html::Escape(status.message()), "</p>"),
                                  session),
                       "text/html; charset=utf-8");
}

void Answer(httplib::Response& response, const absl::StatusOr<std::string>& page,
            const DashboardSession* session) {
  if (!page.ok()) return Fail(response, page.status(), session);
  response.set_content(*page, "text/html; charset=utf-8");
}

void Png(httplib::Response& response, const std::string& png) {
  response.set_header("Cache-Control", "no-cache");
  response.set_content(png, "image/png");
}

// Event streams hold a thread of the pool each while their page is open: at most this many, so
// that ordinary requests always find one.
constexpr int kMaxStreams = 48;
constexpr int kThreads = 64;

}  // namespace

// An event stream that sends `payload()` whenever it changes, waking on scheduler changes and
// at least every second, until the browser goes, its session ends or the dashboard stops.
// `payload` is called once here first: a stream of something that does not exist is a 404
// (an EventSource gives up on it), not an empty stream it would reopen every few seconds.
void Dashboard::Stream(const httplib::Request& request, httplib::Response& response,
                       std::function<absl::StatusOr<std::string>()> payload) {
  if (absl::StatusOr<std::string> first = payload(); !first.ok()) {
    response.status = HttpStatus(first.status().code());
    response.set_content(std::string(first.status().message()), "text/plain");
    return;
  }
  if (streams_.fetch_add(1) >= kMaxStreams) {
    streams_.fetch_sub(1);
    response.status = 503;
    response.set_content("too many open live pages\n", "text/plain");
    return;
  }
  response.set_header("Cache-Control", "no-cache");
  auto last = std::make_shared<std::string>();
  auto version = std::make_shared<uint64_t>(0);
  const std::string session_id = CookieValue(request, kCookie);
  Scheduler* scheduler = scheduler_;
  const std::atomic<bool>* stopping = &stopping_;
  std::atomic<int>* streams = &streams_;
  response.set_chunked_content_provider(
      "text/event-stream",
      [this, scheduler, stopping, payload, last, version, session_id](size_t,
                                                                      httplib::DataSink& sink) {
        if (stopping->load() || !sink.is_writable() || !sessions_.Find(session_id)) return false;
        if (!last->empty())
          *version = scheduler->WaitForChange(*version, absl::Seconds(1));
        else
          *version = scheduler->ChangeVersion();
        absl::StatusOr<std::string> data = payload();
        if (!data.ok()) return false;
        if (*data == *last) {
          static const std::string kKeepAlive = ": .\n\n";
          return sink.write(kKeepAlive.data(), kKeepAlive.size());
        }
        *last = *data;
        const std::string event = absl::StrCat("data: ", *data, "\n\n");
        return sink.write(event.data(), event.size());
      },
      [streams](bool) { streams->fetch_sub(1); });
}

namespace {

void SignedOut(httplib::Response& response) {
  response.status = 401;
  response.set_content("sign in first\n", "text/plain");
}

// Whether the rows have a column `key`.
bool HasColumn(const std::vector<v1::ResultRow>& rows, const std::string& key) {
  ResultColumns columns;
  for (const v1::ResultRow& row : rows) columns.Add(row);
  return columns.Has(key);
}

// A download's file name: letters, digits, '.', '_' and '-' only, else `fallback`.
std::string SafeFileName(const std::string& name, const std::string& fallback) {
  if (name.empty() || name.size() > 200) return fallback;
  for (char c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') {
      return fallback;
    }
  }
  return name;
}

// Whether a POST carries its session's CSRF token; answers 403 when it does not.
bool CsrfOk(const httplib::Request& request, httplib::Response& response,
            const DashboardSession& session) {
  if (request.get_param_value("csrf") == session.csrf) return true;
  Fail(response, absl::PermissionDeniedError("csrf: missing or not this session's token"),
       &session);
  return false;
}

}  // namespace

Dashboard::Dashboard(const DashboardOptions& options, Catalog* catalog, Scheduler* scheduler,
                     storage::Database* db, const TokenTable* tokens, const Clock* clock)
    : options_(options),
      catalog_(catalog),
      scheduler_(scheduler),
      db_(db),
      tokens_(tokens),
      clock_(clock),
      sessions_(clock, options.session_ms),
      reader_(catalog, db),
      cache_(catalog, scheduler, &reader_) {}

absl::StatusOr<std::unique_ptr<Dashboard>> Dashboard::Start(const DashboardOptions& options,
                                                            Catalog* catalog, Scheduler* scheduler,
                                                            storage::Database* db,
                                                            const TokenTable* tokens,
                                                            const Clock* clock) {
  std::unique_ptr<Dashboard> d(new Dashboard(options, catalog, scheduler, db, tokens, clock));
  if (options.cert_path.empty()) {
    d->http_ = std::make_unique<httplib::Server>();
  } else {
    auto tls =
        std::make_unique<httplib::SSLServer>(options.cert_path.c_str(), options.key_path.c_str());
    if (!tls->is_valid()) {
      return absl::InvalidArgumentError(absl::StrCat("--http-listen: cannot use certificate ",
                                                     options.cert_path, " and key ",
                                                     options.key_path));
    }
    d->http_ = std::move(tls);
  }
  // Event streams hold a thread each while a page is open.
  d->http_->new_task_queue = [] { return new httplib::ThreadPool(kThreads); };
  d->Route();
  absl::StatusOr<std::string> address =
      ListenInBackground(*d->http_, options.listen, "--http-listen", &d->thread_);
  if (!address.ok()) return address.status();
  d->address_ = *std::move(address);
  return d;
}

Dashboard::~Dashboard() {
  stopping_ = true;
  if (http_) http_->stop();
  if (thread_.joinable()) thread_.join();
}

void Dashboard::Route() {
  httplib::Server& http = *http_;
  const bool secure = !options_.cert_path.empty();

  // Every request but the sign-in page and the static files needs a session. (The CSRF token of
  // a POST is checked in its handler: the form body is read after this handler runs.)
  http.set_pre_routing_handler(
      [this](const httplib::Request& request, httplib::Response& response) {
        if (request.path == "/login" || absl::StartsWith(request.path, "/static/")) {
          return httplib::Server::HandlerResponse::Unhandled;
        }
        std::optional<DashboardSession> session = sessions_.Find(CookieValue(request, kCookie));
        if (!session) {
          if (request.method == "GET" && !absl::StartsWith(request.path, "/events/")) {
            response.set_redirect("/login", 303);
          } else {
            response.status = 401;
            response.set_content("sign in first\n", "text/plain");
          }
          return httplib::Server::HandlerResponse::Handled;
        }
        return httplib::Server::HandlerResponse::Unhandled;
      });
  auto session_of = [this](const httplib::Request& request) {
    return sessions_.Find(CookieValue(request, kCookie));
  };
  auto context = [this](const DashboardSession& session) {
    return PageContext{catalog_, &session, clock_->NowMs(), options_.lease_ms};
  };

  http.Get("/static/dashboard.css", [](const httplib::Request&, httplib::Response& response) {
    response.set_content(kDashboardCss, "text/css; charset=utf-8");
  });
  http.Get("/static/dashboard.js", [](const httplib::Request&, httplib::Response& response) {
    response.set_content(kDashboardJs, "text/javascript; charset=utf-8");
  });
  http.Get("/login", [](const httplib::Request&, httplib::Response& response) {
    response.set_content(LoginPage(""), "text/html; charset=utf-8");
  });
  http.Post("/login", [this, secure](const httplib::Request& request, httplib::Response& response) {
    const std::optional<Role> role = tokens_->RoleOf(request.get_param_value("token"));
    if (!role || *role == Role::kWorker) {
      response.status = role ? 403 : 401;
      response.set_content(
          LoginPage(role ? "worker tokens cannot sign in to the dashboard" : "unknown token"),
          "text/html; charset=utf-8");
      return;
    }
    const DashboardSession session = sessions_.Create(*role);
    response.set_header(
        "Set-Cookie",
        absl::StrCat(kCookie, "=", session.id, "; Path=/; HttpOnly; SameSite=Strict",
                     secure ? "; Secure" : "", "; Max-Age=", options_.session_ms / 1000));
    response.set_redirect("/", 303);
  });
  http.Post("/logout", [=](const httplib::Request& request, httplib::Response& response) {
    const auto session = session_of(request);
    if (!session) return SignedOut(response);  // expired since the pre-routing check
    if (!CsrfOk(request, response, *session)) return;
    sessions_.Remove(session->id);
    response.set_header("Set-Cookie", absl::StrCat(kCookie,
                                                   "=; Path=/; HttpOnly; "
                                                   "SameSite=Strict; Max-Age=0"));
    response.set_redirect("/login", 303);
  });

  http.Get("/", [=](const httplib::Request& request, httplib::Response& response) {
    const auto session = session_of(request);
    if (!session) return SignedOut(response);  // expired since the pre-routing check
    absl::StatusOr<std::shared_ptr<const DashboardCache::SweepList>> list = cache_.GetSweeps();
    if (!list.ok()) return Fail(response, list.status(), &*session);
    Answer(response, SweepsPage(context(*session), **list), &*session);
  });
  http.Get("/workers", [=](const httplib::Request& request, httplib::Response& response) {
    const auto session = session_of(request);
    if (!session) return SignedOut(response);  // expired since the pre-routing check
    Answer(response, WorkersPage(context(*session)), &*session);
  });
  http.Get(R"(/sweeps/([^/]+))", [=](const httplib::Request& request, httplib::Response& response) {
    const auto session = session_of(request);
    if (!session) return SignedOut(response);  // expired since the pre-routing check
    absl::StatusOr<std::shared_ptr<const DashboardCache::Sweep>> sweep =
        cache_.GetSweep(request.matches[1]);
    if (!sweep.ok()) return Fail(response, sweep.status(), &*session);
    ResultQuery query;
    query.filter = request.get_param_value("filter");
    query.sort = request.get_param_value("sort");
    query.descending = request.get_param_value("desc") == "1";
    if (!absl::SimpleAtoi(request.get_param_value("page"), &query.page)) query.page = 1;
    const DashboardCache::Results* results = (*sweep)->results.get();
    if (results == nullptr) {
      Answer(response, SweepPage(context(*session), **sweep, {}, query, ""), &*session);
      return;
    }
    const std::string groups =
        results->report.ok()
            ? GroupsSection(**results->report)
            : absl::StrCat("<p class=\"error\">", html::Escape(results->report.status().message()),
                           "</p>");
    if (!query.sort.empty() && !HasColumn(results->rows, query.sort)) query.sort.clear();
    const auto order = DashboardCache::Order(*results, query.sort, query.descending);
    Answer(response, SweepPage(context(*session), **sweep, *order, query, groups), &*session);
  });
  // A sweep's report as its latest results have it.
  auto report_of =
      [this](const std::string& sweep_ref) -> absl::StatusOr<std::shared_ptr<const SweepReport>> {
    auto sweep = cache_.GetSweep(sweep_ref, /*wait=*/true);
    if (!sweep.ok()) return sweep.status();
    return (*sweep)->results->report;
  };
  http.Get(R"(/sweeps/(\d+)/figures/([a-z0-9-]+\.png))",
           [=](const httplib::Request& request, httplib::Response& response) {
             const auto session = session_of(request);
             if (!session) return SignedOut(response);  // expired since the pre-routing check
             auto entry = report_of(request.matches[1]);
             if (!entry.ok()) return Fail(response, entry.status(), &*session);
             for (const report::Figure& f : (*entry)->figures) {
               if (f.name == request.matches[2]) return Png(response, f.png);
             }
             Fail(response, absl::NotFoundError("no such figure"), &*session);
           });
  http.Get(R"(/sweeps/(\d+)/groups/(\d+/[a-z-]+\.png))",
           [=](const httplib::Request& request, httplib::Response& response) {
             const auto session = session_of(request);
             if (!session) return SignedOut(response);  // expired since the pre-routing check
             auto entry = report_of(request.matches[1]);
             if (!entry.ok()) return Fail(response, entry.status(), &*session);
             auto it = (*entry)->group_figures.find(request.matches[2]);
             if (it == (*entry)->group_figures.end()) {
               return Fail(response, absl::NotFoundError("no such figure"), &*session);
             }
             Png(response, it->second);
           });
  http.Get("/compare", [=](const httplib::Request& request, httplib::Response& response) {
    const auto session = session_of(request);
    if (!session) return SignedOut(response);  // expired since the pre-routing check
    auto entry = report_of(request.get_param_value("sweep"));
    if (!entry.ok()) return Fail(response, entry.status(), &*session);
    std::vector<int> groups;
    for (size_t i = 0; i < request.get_param_value_count("group"); ++i) {
      int g = -1;
      if (!absl::SimpleAtoi(request.get_param_value("group", i), &g)) g = -1;
      groups.push_back(g);
    }
    Answer(response, ComparePage(**entry, groups, *session), &*session);
  });
  http.Get(R"(/jobs/([0-9a-f]+))",
           [=](const httplib::Request& request, httplib::Response& response) {
             const auto session = session_of(request);
             if (!session) return SignedOut(response);  // expired since the pre-routing check
             Answer(response, JobPage(context(*session), request.matches[1]), &*session);
           });
  http.Get(R"(/jobs/([0-9a-f]+)/loss\.png)", [=](const httplib::Request& request,
                                                 httplib::Response& response) {
    const auto session = session_of(request);
    if (!session) return SignedOut(response);  // expired since the pre-routing check
    absl::StatusOr<v1::GetMetricsResponse> points = catalog_->Metrics(request.matches[1], "loss");
    if (!points.ok()) return Fail(response, points.status(), &*session);
    render::LineChart chart;
    chart.title = "training loss";
    chart.x_label = "optimiser step";
    chart.y_label = "loss (block mean)";
    chart.width = 720;
    chart.height = 420;
    render::Series line;
    line.label = "loss";
    for (const v1::MetricPoint& p : points->points()) {
      if (!std::isfinite(p.value())) continue;
      line.x.push_back(static_cast<double>(p.step()));
      line.y.push_back(p.value());
    }
    if (line.x.empty()) return Fail(response, absl::NotFoundError("no loss yet"), &*session);
    chart.series.push_back(std::move(line));
    absl::StatusOr<std::string> png = render::LineChartPng(chart);
    if (!png.ok()) return Fail(response, png.status(), &*session);
    Png(response, *png);
  });
  for (const char* verb : {"cancel", "retry"}) {
    http.Post(absl::StrCat(R"(/jobs/([0-9a-f]+)/)", verb), [=](const httplib::Request& request,
                                                               httplib::Response& response) {
      const auto session = session_of(request);
      if (!session) return SignedOut(response);  // expired since the pre-routing check
      if (!CsrfOk(request, response, *session)) return;
      if (session->role != Role::kAdmin) {
        return Fail(response,
                    absl::PermissionDeniedError(
                        absl::StrCat("only an admin may ", verb, " jobs from the dashboard")),
                    &*session);
      }
      const std::string job = request.matches[1];
      const absl::Status done = std::string(verb) == "cancel" ? scheduler_->CancelJob(job).status()
                                                              : scheduler_->Retry(job).status();
      if (!done.ok()) return Fail(response, done, &*session);
      response.set_redirect(absl::StrCat("/jobs/", job), 303);
    });
  }
  http.Get(R"(/blobs/([0-9a-f]{64}))", [=](const httplib::Request& request,
                                           httplib::Response& response) {
    const auto session = session_of(request);
    if (!session) return SignedOut(response);  // expired since the pre-routing check
    v1::GetBlobRequest blob;
    blob.set_digest(request.matches[1]);
    const grpc::Status allowed = CheckBlobRead(session->role, blob, scheduler_, db_);
    if (!allowed.ok()) {
      return Fail(response,
                  absl::Status(static_cast<absl::StatusCode>(allowed.error_code()),
                               allowed.error_message()),
                  &*session);
    }
    absl::StatusOr<std::string> data = reader_.Blob(blob.digest());
    if (!data.ok()) return Fail(response, data.status(), &*session);
    const bool png = absl::StartsWith(*data, "\x89PNG");
    const std::string name = request.get_param_value("name");
    if (!png) {
      response.set_header("Content-Disposition",
                          absl::StrCat("attachment; filename=\"",
                                       SafeFileName(name, blob.digest().substr(0, 16)), "\""));
    }
    response.set_content(*data, png ? "image/png" : "application/octet-stream");
  });

  http.Get("/events/sweeps", [=](const httplib::Request& request, httplib::Response& response) {
    Stream(request, response, [this]() -> absl::StatusOr<std::string> {
      absl::StatusOr<std::shared_ptr<const DashboardCache::SweepList>> list = cache_.GetSweeps();
      if (!list.ok()) return list.status();
      return SweepsEvent((*list)->sweeps, (*list)->etas);
    });
  });
  http.Get(R"(/events/sweeps/([^/]+))",
           [=](const httplib::Request& request, httplib::Response& response) {
             const std::string sweep = request.matches[1];
             Stream(request, response, [this, sweep]() -> absl::StatusOr<std::string> {
               // The cached status: one aggregate per change however many streams are open.
               auto cached = cache_.GetSweep(sweep);
               if (!cached.ok()) return cached.status();
               return SweepEvent((*cached)->status);
             });
           });
  http.Get(R"(/events/jobs/([0-9a-f]+))",
           [=](const httplib::Request& request, httplib::Response& response) {
             const std::string job = request.matches[1];
             Stream(request, response, [this, job]() -> absl::StatusOr<std::string> {
               absl::StatusOr<v1::DescribeJobResponse> described = catalog_->Describe(job);
               if (!described.ok()) return described.status();
               return JobEvent(described->job());
             });
           });
}

}  // namespace stitchlab::server
