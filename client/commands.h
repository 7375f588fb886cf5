#pragma once

#include <string>
#include <vector>

#include "client/cli_context.h"

namespace stitchlab::client {

// Each verb returns the process exit code: 0 on success, 1 on error (printed to stderr),
// and for watch, 3 when the sweep ended with failed or cancelled jobs.
// `overrides`: `--set PATH=VALUE` arguments (sweep/sweep_overrides.h), applied to each file.
// `origin`, if given, names the file in the stored spec (the demo's copy of an embedded file).
int SweepSubmit(const CliContext& cli, const std::string& file, bool watch,
                const std::vector<std::string>& overrides = {}, const std::string& origin = "");
int SweepValidate(const CliContext& cli, const std::vector<std::string>& files,
                  const std::vector<std::string>& overrides = {});
int SweepList(const CliContext& cli, int limit);
int SweepStatus(const CliContext& cli, const std::string& sweep);
// The stored sweep file's text headed by comments that name its origin, its overrides and the
// command that submits it again (--format json: the SweepSpec without trials).
int SweepSpecOf(const CliContext& cli, const std::string& sweep);
int SweepWatch(const CliContext& cli, const std::string& sweep);
int SweepCancel(const CliContext& cli, const std::string& sweep);
int SweepPriority(const CliContext& cli, const std::string& sweep, int priority);

int JobsList(const CliContext& cli, const std::string& sweep, const std::string& state, int limit);
int JobsDescribe(const CliContext& cli, const std::string& job_id);
int JobsRetry(const CliContext& cli, const std::string& job_id);
int JobsCancel(const CliContext& cli, const std::string& job_id);
int Metrics(const CliContext& cli, const std::string& job_id, const std::string& key);
int Results(const CliContext& cli, const std::string& sweep, const std::string& filter,
            const std::string& order_by);
int BlobGet(const CliContext& cli, const std::string& digest, const std::string& out_path);
int Workers(const CliContext& cli);
// Downloads a dataset blob (a collect job's output) and writes it as NumPy .npz.
int DatasetExport(const CliContext& cli, const std::string& digest, const std::string& out_path);

}  // namespace stitchlab::client
