#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "server/catalog.h"
#include "server/dashboard_cache.h"
#include "server/dashboard_sessions.h"
#include "stitchlab/v1/service.pb.h"

// The dashboard's pages and live events, as HTML and JSON text built from the catalog. The HTTP
// side (server/dashboard.h) routes requests here and checks who may see what.
namespace stitchlab::server {

struct PageContext {
  Catalog* catalog;
  const DashboardSession* session;  // never null on the pages below
  int64_t now_ms;
  int64_t lease_ms;  // a worker unseen for longer is stale
};

// What the sweep page's result table shows: `filter` in the grammar of `results --filter`,
// sorted by `sort` (a column; "" keeps trial order), one page of `page_size` rows.
struct ResultQuery {
  std::string filter;
  std::string sort;
  bool descending = false;
  int page = 1;
  int page_size = 50;
};

std::string LoginPage(const std::string& error);
std::string SweepsPage(const PageContext& context, const DashboardCache::SweepList& list);
// `order` lists `sweep.results->rows` in the query's sort order (empty while they are null);
// `groups_html` is the per-configuration summary and figures (server/dashboard_report.h).
absl::StatusOr<std::string> SweepPage(const PageContext& context,
                                      const DashboardCache::Sweep& sweep,
                                      const std::vector<int>& order, const ResultQuery& query,
                                      const std::string& groups_html);
absl::StatusOr<std::string> JobPage(const PageContext& context, const std::string& job_id);
absl::StatusOr<std::string> WorkersPage(const PageContext& context);

// Server-sent event payloads (JSON): every sweep's counts; one sweep's; one job's progress.
std::string SweepsEvent(const v1::ListSweepsResponse& sweeps, const std::vector<double>& etas);
std::string SweepEvent(const v1::SweepStatus& status);
std::string JobEvent(const v1::Job& job);

}  // namespace stitchlab::server
