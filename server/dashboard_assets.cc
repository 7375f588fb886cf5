#include "server/dashboard_assets.h"

namespace stitchlab::server {

const char kDashboardCss[] = R"css(
body { font: 14px/1.45 system-ui, sans-serif; margin: 0; color: #222; background: #fafafa; }
header { background: #263238; color: #eceff1; padding: 8px 20px; display: flex; gap: 18px;
         align-items: center; }
header a { color: #eceff1; text-decoration: none; }
header a.active { border-bottom: 2px solid #80cbc4; }
header .who { margin-left: auto; font-size: 12px; opacity: .8; }
header form { display: inline; }
main { padding: 16px 20px; }
h1 { font-size: 20px; margin: 4px 0 12px; } h2 { font-size: 16px; margin: 22px 0 8px; }
table { border-collapse: collapse; background: #fff; font-size: 13px; }
th, td { border: 1px solid #ddd; padding: 3px 8px; text-align: left; white-space: nowrap; }
th { background: #eceff1; } th a { color: inherit; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
.bar { width: 180px; height: 12px; background: #e0e0e0; display: inline-block;
       vertical-align: middle; position: relative; }
.bar span { position: absolute; top: 0; bottom: 0; left: 0; }
.bar .ok { background: #43a047; } .bar .bad { background: #e53935; }
.bar .run { background: #fdd835; }
.state-succeeded { color: #2e7d32; } .state-failed, .state-cancelled { color: #c62828; }
.state-leased { color: #f9a825; }
.muted { color: #777; } .error { color: #c62828; }
.figures img { max-width: 640px; border: 1px solid #ddd; margin: 0 12px 12px 0;
               background: #fff; }
.scroll { overflow-x: auto; max-width: 100%; }
pre { background: #fff; border: 1px solid #ddd; padding: 8px; max-width: 900px;
      overflow: auto; font-size: 12px; }
form.filter input[type=text] { width: 420px; }
.diff { background: #fff3e0; }
.login { max-width: 380px; margin: 80px auto; background: #fff; padding: 24px;
         border: 1px solid #ddd; }
.login input[type=password] { width: 100%; box-sizing: border-box; margin: 8px 0; }
)css";

// Live updates: an element with data-events="URL" listens to that server-sent event stream;
// each message is JSON, and elements below it with data-field="NAME" take its NAME (text),
// data-bar the counts of a progress bar, data-reload an image reloaded when "step" changes.
// A sweeps table (data-sweep-rows) gets one row per sweep in the message's "sweeps".
const char kDashboardJs[] = R"js(
function setBar(bar, c) {
  const total = Math.max(1, c.total);
  const parts = {ok: c.succeeded, bad: c.failed + c.cancelled, run: c.running};
  let left = 0;
  for (const cls of ['ok', 'bad', 'run']) {
    const span = bar.querySelector('.' + cls);
    const width = 100 * parts[cls] / total;
    span.style.left = left + '%'; span.style.width = width + '%'; left += width;
  }
}
function fill(root, data) {
  for (const el of root.querySelectorAll('[data-field]')) {
    const v = data[el.dataset.field];
    if (v !== undefined) el.textContent = v;
  }
  for (const bar of root.querySelectorAll('[data-bar]')) setBar(bar, data);
  for (const img of root.querySelectorAll('img[data-reload]')) {
    if (img.dataset.step !== String(data.step)) {
      img.dataset.step = data.step;
      img.src = img.dataset.reload + '?step=' + data.step;
    }
  }
}
function sweepRow(s) {
  const tr = document.createElement('tr');
  tr.dataset.sweep = s.id;
  tr.innerHTML = '<td class="num">' + s.id + '</td><td><a></a></td>' +
    '<td><span class="bar" data-bar><span class="ok"></span><span class="bad"></span>' +
    '<span class="run"></span></span></td>' +
    '<td class="num"><span data-field="succeeded"></span>/<span data-field="total"></span></td>' +
    '<td class="num" data-field="failed"></td><td class="num" data-field="running"></td>' +
    '<td class="num" data-field="waiting"></td><td data-field="eta"></td>' +
    '<td data-field="state"></td><td data-field="created"></td>';
  const a = tr.querySelector('a'); a.href = '/sweeps/' + s.id; a.textContent = s.name;
  return tr;
}
for (const root of document.querySelectorAll('[data-events]')) {
  const source = new EventSource(root.dataset.events);
  source.onmessage = (event) => {
    const data = JSON.parse(event.data);
    if (root.hasAttribute('data-sweep-rows')) {
      const body = root.querySelector('tbody');
      for (const s of data.sweeps) {
        let tr = body.querySelector('tr[data-sweep="' + s.id + '"]');
        if (!tr) { tr = sweepRow(s); body.prepend(tr); }
        fill(tr, s);
      }
      root.dataset.updates = String(Number(root.dataset.updates || 0) + 1);
    } else {
      fill(root, data);
      root.dataset.updates = String(Number(root.dataset.updates || 0) + 1);
    }
  };
}
// A sweep page shown before its results were first read reloads itself until they are there.
if (document.getElementById('computing')) setTimeout(() => location.reload(), 1000);
)js";

}  // namespace stitchlab::server
