"""The web dashboard in a real browser (headless Chromium over the DevTools protocol), against a
real coordinator and worker running a tiny study and a probe sweep.

  dashboard_test.py STITCHLABD WORKER CLI REPO_ROOT [SCREENS_DIR]

With SCREENS_DIR (docs/screens to refresh the committed ones) it saves one screenshot per page.
"""

import json
import os
import re
import subprocess
import sys
import tempfile
import time
import unittest
import urllib.error
import urllib.request

from browser import Browser

STITCHLABD, WORKER, CLI, REPO = sys.argv[1:5]
SCREENS = sys.argv[5] if len(sys.argv) > 5 else None
USER, ADMIN, WORKER_TOKEN = ("dash-user-token-0123456789", "dash-admin-token-0123456789",
                             "dash-worker-token-0123456789")


def await_line(path, pattern, process, timeout=30):
    deadline = time.time() + timeout
    while time.time() < deadline:
        with open(path) as f:
            match = re.search(pattern, f.read())
        if match:
            return match.group(1)
        if process.poll() is not None:
            raise RuntimeError(open(path).read())
        time.sleep(0.1)
    raise RuntimeError(f"no line matching {pattern} in {path}")


class DashboardTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.mkdtemp(prefix="stitchlab-dashboard-")
        tokens = os.path.join(cls.directory, "tokens")
        with open(tokens, "w") as f:
            f.write(f"user {USER} alice\nadmin {ADMIN} root\nworker {WORKER_TOKEN} w\n")
        log = os.path.join(cls.directory, "stitchlabd.log")
        cls.log = open(log, "w")
        cls.server = subprocess.Popen(
            [STITCHLABD, "--db", os.path.join(cls.directory, "db.sqlite"), "--tokens", tokens,
             "--listen", "127.0.0.1:0", "--http-listen", "127.0.0.1:0"],
            stdout=cls.log, stderr=subprocess.STDOUT)
        cls.addClassCleanup(cls.stop, cls.server)  # also when setUpClass fails below
        cls.address = await_line(log, r"listening on (\S+)", cls.server)
        cls.base = "http://" + await_line(log, r"dashboard on http://(\S+)/", cls.server)
        cls.worker_log = open(os.path.join(cls.directory, "worker.log"), "w")
        cls.worker = subprocess.Popen(
            [WORKER, "--coordinator", cls.address, "--token", WORKER_TOKEN, "--threads", "1",
             "--name", "dash-worker"], stdout=cls.worker_log, stderr=subprocess.STDOUT)
        cls.addClassCleanup(cls.stop, cls.worker)
        cls.cli("--progress", "none", "sweep", "submit",
                os.path.join(REPO, "tests/testdata/tiny-study.yaml"), "--watch")
        cls.study = cls.cli_json("sweep", "list")[0]["id"]
        cls.browser = Browser()
        cls.addClassCleanup(cls.browser.close)

    @staticmethod
    def stop(process):
        process.terminate()
        process.wait(timeout=30)

    @classmethod
    def cli(cls, *args):
        return subprocess.run([CLI, "--coordinator", cls.address, "--token", USER, *args],
                              check=True, capture_output=True, text=True).stdout

    @classmethod
    def cli_json(cls, *args):
        return json.loads(cls.cli("--format", "json", *args))

    def sign_in(self, token):
        b = self.browser
        b.goto(self.base + "/login")
        b.evaluate(f"document.getElementById('token').value = {json.dumps(token)}; "
                   "document.querySelector('form.login').submit(); true")
        b.wait_for("document.readyState === 'complete' && "
                   "(document.getElementById('sweeps') || document.getElementById('login-error'))"
                   " !== null")

    def shoot(self, name):
        if SCREENS:
            os.makedirs(SCREENS, exist_ok=True)
            self.browser.screenshot(os.path.join(SCREENS, name + ".png"))

    def table(self, selector):
        return self.browser.evaluate(
            f"(() => {{ const t = document.querySelector({json.dumps(selector)});"
            " return {headers: [...t.querySelectorAll('thead th')].map(th =>"
            " th.textContent.replace(/ [▲▼]$/, '')),"
            " rows: [...t.querySelectorAll('tbody tr')].map(tr =>"
            " [...tr.querySelectorAll('td')].map(td => td.textContent))}; })()")

    def test_1_sign_in_is_refused_without_a_user_token(self):
        b = self.browser
        b.goto(self.base + "/")
        self.assertTrue(b.evaluate("location.pathname") == "/login")
        self.sign_in(WORKER_TOKEN)
        self.assertIn("worker tokens cannot sign in",
                      b.evaluate("document.getElementById('login-error').textContent"))
        self.sign_in("not-a-token-at-all-0000")
        self.assertEqual(b.evaluate("document.getElementById('login-error').textContent"),
                         "unknown token")
        # Without a session the pages and streams answer nothing but a redirect or 401.
        with self.assertRaises(urllib.error.HTTPError) as refused:
            urllib.request.urlopen(self.base + "/events/sweeps", timeout=10)
        self.assertEqual(refused.exception.code, 401)
        self.shoot("sign-in")

    def goto_sweep(self, query=""):
        """Opens the study's sweep page and waits for its results: a sweep's first view shows
        its counts while its results are read, and reloads itself until they are there."""
        self.browser.goto(f"{self.base}/sweeps/{self.study}{query}")
        self.browser.wait_for("document.getElementById('results') !== null"
                              " || document.getElementById('error') !== null")

    def test_2_the_result_table_equals_the_cli(self):
        self.sign_in(USER)
        b = self.browser
        b.goto(f"{self.base}/sweeps/{self.study}")
        # The first view of the sweep: its progress at once, its results after a reload.
        self.assertTrue(b.evaluate("document.getElementById('progress') !== null"))
        self.goto_sweep()
        self.assertFalse(b.evaluate("document.getElementById('computing') !== null"))
        table = self.table("#results")
        cli = self.cli_json("results", str(self.study))
        self.assertEqual(table["headers"], list(cli[0].keys()))
        self.assertEqual(len(table["rows"]), len(cli))
        for cells, row in zip(table["rows"], cli):
            for header, cell in zip(table["headers"], cells):
                want = row[header]
                if header == "job":
                    self.assertTrue(want.startswith(cell), (cell, want))
                elif isinstance(want, (int, float)) and not isinstance(want, bool):
                    self.assertEqual(float(cell), float(want), header)
                else:
                    self.assertEqual(cell, str(want), header)
        # The configurations: one row per architecture, with the CLI report's columns.
        groups = self.table("#configurations")
        self.assertEqual(len(groups["rows"]), 2)
        self.assertEqual(groups["headers"][:4], ["compare", "model", "seeds", "completion"])
        self.shoot("sweep")

    def test_3_a_filter_narrows_the_table(self):
        self.sign_in(USER)
        b = self.browser
        self.goto_sweep()
        before = len(self.table("#results")["rows"])
        b.evaluate("document.getElementById('filter').value = 'stage == sample';"
                   "document.querySelector('form.filter').submit(); true")
        b.wait_for("location.search.includes('filter=stage')")
        b.wait_for("document.getElementById('results') !== null")
        table = self.table("#results")
        stage = table["headers"].index("stage")
        self.assertEqual(len(table["rows"]), 2)
        self.assertLess(len(table["rows"]), before)
        self.assertEqual({row[stage] for row in table["rows"]}, {"sample"})
        cli = self.cli_json("results", str(self.study), "--filter", "stage == sample")
        self.assertEqual(len(cli), 2)
        # A bad expression is an error naming what is wrong, not an empty table.
        self.goto_sweep("?filter=stage%20~~%20x")
        self.assertIn("filter", b.evaluate("document.getElementById('error').textContent"))

    def test_4_figures_load(self):
        self.sign_in(USER)
        b = self.browser
        self.goto_sweep()
        b.wait_for("[...document.querySelectorAll('#figures img')].every(i => i.complete)")
        widths = b.evaluate("[...document.querySelectorAll('#figures img')]"
                            ".map(i => [i.alt, i.naturalWidth])")
        names = [name for name, width in widths]
        self.assertIn("outcomes.png", names)
        self.assertIn("loss.png", names)
        self.assertTrue(all(width == 900 for name, width in widths), widths)
        # A job page: the train job's loss curve and its stored outputs.
        jobs = self.cli_json("jobs", "list", "--sweep", str(self.study))
        train = next(j["id"] for j in jobs if j["kind"] == "train")
        b.goto(f"{self.base}/jobs/{train}")
        b.wait_for("document.getElementById('loss').complete")
        self.assertGreater(b.evaluate("document.getElementById('loss').naturalWidth"), 0)
        self.assertIn("succeeded", b.evaluate("document.getElementById('job').textContent"))
        self.shoot("job")
        # Compare two configurations: what differs is marked.
        b.goto(f"{self.base}/compare?sweep={self.study}&group=0&group=1")
        compare = self.table("#compare-table")
        self.assertEqual(len(compare["headers"]), 3)
        self.assertGreater(b.evaluate("document.querySelectorAll('#compare-table .diff').length"),
                           0)
        b.wait_for("[...document.querySelectorAll('#compare-table img')].every(i => i.complete)")
        self.assertTrue(b.evaluate("[...document.querySelectorAll('#compare-table img')]"
                                   ".every(i => i.naturalWidth > 0)"))
        self.shoot("compare")

    def test_5_progress_arrives_while_a_job_runs(self):
        self.sign_in(USER)
        b = self.browser
        b.goto(self.base + "/")
        b.wait_for("Number(document.getElementById('sweeps').dataset.updates || 0) >= 1")
        self.cli("sweep", "submit", os.path.join(REPO, "docs/sweeps/probe-demo.yaml"))
        probe = self.cli_json("sweep", "list")[0]["id"]
        row = f"document.querySelector('#sweeps tr[data-sweep=\"{probe}\"]')"
        b.wait_for(f"{row} !== null", timeout=30)
        seen = set()
        deadline = time.time() + 60
        while time.time() < deadline:
            text = b.evaluate(f"{row}.querySelector('[data-field=succeeded]').textContent")
            seen.add(int(text))
            if int(text) == 6:
                break
            time.sleep(0.1)
        # Without a reload the row went from some jobs to all six.
        self.assertIn(6, seen)
        self.assertGreater(len(seen), 1, seen)
        self.assertEqual(b.evaluate(f"{row}.querySelector('[data-field=state]').textContent"),
                         "done")
        self.shoot("sweeps")

    def test_6_workers_are_listed(self):
        self.sign_in(USER)
        b = self.browser
        b.goto(self.base + "/workers")
        table = self.table("#workers")
        cli = self.cli_json("workers")
        self.assertEqual([row[0] for row in table["rows"]], [w["id"] for w in cli])
        self.assertEqual(table["rows"][0][1], "dash-worker")
        self.assertEqual(table["rows"][0][4], "live")
        self.shoot("workers")
        # A live stream of something that does not exist is refused outright (an EventSource
        # gives up on a 404 instead of reopening it every few seconds).
        self.assertEqual(b.evaluate("fetch('/events/sweeps/99999').then(r => r.status)"), 404)
        self.assertEqual(b.evaluate("fetch('/events/jobs/00ff').then(r => r.status)"), 404)
        # A sort by a column the table does not have keeps trial order rather than failing.
        self.goto_sweep("?sort=no_such_column")
        trials = [row[0] for row in self.table("#results")["rows"]]
        self.assertEqual(trials, sorted(trials, key=int))

    def test_7_only_admins_steer_and_every_post_needs_its_csrf_token(self):
        jobs = self.cli_json("jobs", "list", "--sweep", str(self.study))
        sample = next(j["id"] for j in jobs if j["kind"] == "sample")
        b = self.browser
        self.sign_in(USER)
        b.goto(f"{self.base}/jobs/{sample}")
        self.assertIsNone(b.evaluate("document.getElementById('retry')"))
        post = ("fetch('/jobs/" + sample + "/retry', {method: 'POST', headers: {'Content-Type':"
                " 'application/x-www-form-urlencoded'}, body: %s}).then(r => r.status)")
        csrf = "'csrf=' + document.querySelector('input[name=csrf]').value"
        self.assertEqual(b.evaluate(post % csrf), 403)  # a user, with a valid token
        self.sign_in(ADMIN)
        b.goto(f"{self.base}/jobs/{sample}")
        self.assertIsNotNone(b.evaluate("document.getElementById('retry')"))
        self.assertEqual(b.evaluate(post % "'csrf=wrong'"), 403)
        self.assertEqual(b.evaluate(post % "''"), 403)
        # The cookie is out of scripts' reach.
        self.assertEqual(b.evaluate("document.cookie"), "")
        before = [j for j in self.cli_json("jobs", "list", "--sweep", str(self.study))
                  if j["id"] == sample][0]
        self.assertEqual(before["state"], "succeeded")


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
