#pragma once

// The dashboard's style sheet and script, compiled into the coordinator: nothing loads from
// elsewhere at run time.
namespace stitchlab::server {

extern const char kDashboardCss[];
extern const char kDashboardJs[];

}  // namespace stitchlab::server
