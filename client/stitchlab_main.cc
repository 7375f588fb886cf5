// stitchlab: the user's command line. Builds the verb tree and dispatches; the verbs live in
// sweep_commands.cc, job_commands.cc and demo.cc.
#include <cstdio>
#include <cstdlib>

#include "CLI/CLI.hpp"
#include "client/commands.h"
#include "client/demo.h"
#include "client/report.h"

namespace {
std::string Env(const char* name) {
  const char* value = std::getenv(name);
  return value ? value : "";
}

// A verb group given without its verb ("stitchlab sweep") lists its verbs, one line each, as
// --help does, and exits 1.
void ListVerbsWhenNoneGiven(CLI::App* group, int& code) {
  group->require_subcommand(0, 1);
  group->callback([group, &code] {
    if (!group->get_subcommands().empty()) return;
    std::fprintf(stderr, "%s", group->help().c_str());
    code = 1;
  });
}

}  // namespace

int main(int argc, char** argv) {
  using namespace stitchlab::client;
  CLI::App app{"stitchlab: compositional-generalization experiments as a service"};
  int code = 0;
  ListVerbsWhenNoneGiven(&app, code);
  CliContext cli;
  cli.channel.address = Env("STITCHLAB_COORDINATOR");
  cli.channel.token = Env("STITCHLAB_TOKEN");
  app.add_option("--coordinator", cli.channel.address, "HOST:PORT (env STITCHLAB_COORDINATOR)");
  app.add_option("--token", cli.channel.token, "bearer token (env STITCHLAB_TOKEN)");
  app.add_option("--tls-ca", cli.channel.tls_ca_path, "PEM CA: connect with TLS");
  app.add_option("--tls-cert", cli.channel.tls_cert_path, "PEM client certificate (mutual TLS)");
  app.add_option("--tls-key", cli.channel.tls_key_path, "PEM client key (mutual TLS)");
  app.add_option("--format", cli.format, "output of listings")
      ->check(CLI::IsMember({"table", "csv", "json"}))
      ->capture_default_str();
  app.add_option("--progress", cli.progress,
                 "how watch and demo show progress: a live bar (tty), a line per job state "
                 "change and per running job every 30 s (plain), or nothing; auto: tty on a "
                 "terminal, plain otherwise")
      ->check(CLI::IsMember({"auto", "tty", "plain", "none"}))
      ->capture_default_str();

  std::vector<std::string> files;
  std::string file, sweep, job, state, filter, order_by, digest, out, key;
  int limit = 0;
  bool watch = false;

  CLI::App* sweep_cmd = app.add_subcommand("sweep", "submit and follow sweeps");
  ListVerbsWhenNoneGiven(sweep_cmd, code);
  auto* submit = sweep_cmd->add_subcommand("submit", "expand a sweep file and submit it");
  submit->add_option("FILE", file)->required()->check(CLI::ExistingFile);
  submit->add_flag("--watch", watch, "follow progress until the sweep ends");
  std::vector<std::string> overrides;
  constexpr char kSetHelp[] =
      "override a value of the file: STAGE.FIELD=VALUE (train.train.steps=20000), "
      "parameters.KEY=VALUE or name=VALUE; repeatable, recorded in the stored sweep";
  submit->add_option("--set", overrides, kSetHelp)->allow_extra_args(false);
  submit->callback([&] { code = SweepSubmit(cli, file, watch, overrides); });
  auto* validate = sweep_cmd->add_subcommand(
      "validate", "print the expanded trials and their jobs; submit nothing");
  validate->add_option("FILE", files, "one or more sweep files")
      ->required()
      ->check(CLI::ExistingFile);
  validate->add_option("--set", overrides, kSetHelp)->allow_extra_args(false);
  validate->callback([&] { code = SweepValidate(cli, files, overrides); });
  auto* list = sweep_cmd->add_subcommand("list", "the newest sweeps");
  list->add_option("--limit", limit, "how many")->check(CLI::NonNegativeNumber);
  list->callback([&] { code = SweepList(cli, limit); });
  for (const char* verb : {"status", "watch", "cancel"}) {
    auto* sub = sweep_cmd->add_subcommand(verb, std::string(verb) + " a sweep (id or name)");
    sub->add_option("SWEEP", sweep)->required();
    const std::string v = verb;
    sub->callback([&, v] {
      code = v == "status" ? SweepStatus(cli, sweep)
                           : (v == "watch" ? SweepWatch(cli, sweep) : SweepCancel(cli, sweep));
    });
  }

  int priority = 0;
  auto* prioritize = sweep_cmd->add_subcommand(
      "priority",
      "set the priority of a sweep's waiting jobs (higher leases first; running and finished jobs "
      "keep theirs)");
  prioritize->add_option("SWEEP", sweep, "id or name")->required();
  prioritize->add_option("PRIORITY", priority, "in [-1000, 1000]")->required();
  prioritize->callback([&] { code = SweepPriority(cli, sweep, priority); });

  auto* spec = sweep_cmd->add_subcommand(
      "spec", "the sweep as submitted: its file's text and --set overrides (id or name)");
  spec->add_option("SWEEP", sweep)->required();
  spec->callback([&] { code = SweepSpecOf(cli, sweep); });

  CLI::App* jobs_cmd = app.add_subcommand("jobs", "inspect and steer jobs");
  ListVerbsWhenNoneGiven(jobs_cmd, code);
  auto* jobs_list = jobs_cmd->add_subcommand("list", "jobs, of one sweep or all");
  jobs_list->add_option("--sweep", sweep, "sweep id or name");
  jobs_list->add_option("--state", state,
                        "pending|ready|leased|succeeded|failed|cancelled, or running (leased) or "
                        "waiting (pending and ready)");
  jobs_list->add_option("--limit", limit, "how many")->check(CLI::NonNegativeNumber);
  jobs_list->callback([&] { code = JobsList(cli, sweep, state, limit); });
  auto* describe = jobs_cmd->add_subcommand("describe", "a job's spec, outputs, result, events");
  describe->add_option("JOB", job, "id or unique prefix")->required();
  describe->callback([&] { code = JobsDescribe(cli, job); });
  auto* retry = jobs_cmd->add_subcommand("retry", "requeue a failed or cancelled job");
  retry->add_option("JOB", job)->required();
  retry->callback([&] { code = JobsRetry(cli, job); });
  auto* cancel = jobs_cmd->add_subcommand("cancel", "cancel a job and its descendants");
  cancel->add_option("JOB", job)->required();
  cancel->callback([&] { code = JobsCancel(cli, job); });

  auto* metrics = app.add_subcommand("metrics", "a job's metric series");
  metrics->add_option("JOB", job)->required();
  metrics->add_option("--key", key, "one series (default: all)");
  metrics->callback([&] { code = Metrics(cli, job, key); });

  auto* results = app.add_subcommand("results", "result table of a sweep");
  results->add_option("SWEEP", sweep)->required();
  results->add_option("--filter", filter, "e.g. 'train.model.architecture==eqnet, completion>0.9'");
  results->add_option("--order-by", order_by, "column; prefix '-' for descending");
  results->callback([&] { code = Results(cli, sweep, filter, order_by); });

  auto* blob = app.add_subcommand("blob", "stored blobs");
  ListVerbsWhenNoneGiven(blob, code);
  auto* blob_get = blob->add_subcommand("get", "download and verify a blob");
  blob_get->add_option("DIGEST", digest)->required();
  blob_get->add_option("-o,--output", out, "file to write")->required();
  blob_get->callback([&] { code = BlobGet(cli, digest, out); });

  auto* report = app.add_subcommand("report", "write a sweep's Markdown report with figures");
  report->add_option("SWEEP", sweep)->required();
  report->add_option("-o,--output", out, "folder for report.md and the PNG figures")->required();
  report->callback([&] { code = Report(cli, sweep, out); });

  app.add_subcommand("workers", "registered workers")->callback([&] { code = Workers(cli); });

  auto* dataset = app.add_subcommand("dataset", "datasets of collect jobs");
  ListVerbsWhenNoneGiven(dataset, code);
  auto* dataset_export = dataset->add_subcommand("export", "write a dataset blob as NumPy .npz");
  dataset_export->add_option("DIGEST", digest, "the collect job's dataset output")->required();
  dataset_export->add_option("-o,--output", out, "the .npz file to write")->required();
  std::string npz_format = "npz";
  dataset_export->add_option("--format", npz_format, "file format")
      ->check(CLI::IsMember({"npz"}))
      ->capture_default_str();
  dataset_export->callback([&] { code = DatasetExport(cli, digest, out); });

  DemoOptions demo;
  auto* demo_cmd = app.add_subcommand("demo", "run the demo sweep on a local coordinator + worker");
  demo_cmd->add_option("--dir", demo.dir, "where the database and logs go")->capture_default_str();
  demo_cmd->add_option("--threads", demo.threads, "threads per job")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  demo_cmd->add_option("--slots", demo.slots, "jobs the worker runs at once")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  demo_cmd->add_option("--sweep", demo.sweep_file, "run this sweep file instead of the demo study")
      ->check(CLI::ExistingFile);
  demo_cmd
      ->add_option("--set", demo.overrides,
                   "override a value of the demo study or --sweep file, as `sweep submit "
                   "--set` does (collect.seed=1)")
      ->allow_extra_args(false);
  demo_cmd->add_flag("--ui",
                     "also serve the web dashboard (on --ui-listen) while the demo "
                     "runs and after it, until Ctrl-C");
  std::string ui_listen = "127.0.0.1:8080";
  demo_cmd->add_option("--ui-listen", ui_listen, "HOST:PORT of the demo's dashboard")
      ->capture_default_str();
  demo_cmd->callback([&] {
    if (demo_cmd->count("--ui") > 0) demo.ui_listen = ui_listen;
    demo.progress = cli.progress;
    code = RunDemo(demo);
  });

  CLI11_PARSE(app, argc, argv);
  return code;
}
