// `animate3d batch`'s planning as plain functions: which files a batch rigs, what each asset is
// called, which share of them a task of a split does, and the reports it reads and writes
// (OUTDIR/NAME/report.json, OUTDIR/assets.txt, OUTDIR/batch.json, OUTDIR/batch.csv; formats in
// docs/formats.md). The command that runs the assets (each in a child process) is
// app/cli/cli_batch.cpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace a3d {

// One file a batch found. `relative` names it from the INPUT it came from, '/' between names:
// the path below a folder, the line of a list file, or the path as given for a file named on
// the command line. `file` is the path to open (the INPUT joined with it).
struct BatchInput {
  std::filesystem::path file;
  std::string relative;
};

// The file name's suffix among `extensions` (lower case, with the dot, multi-part ones such
// as ".mesh.xml" matched whole, the longest that fits), compared without case; empty when
// none fits.
std::string batch_suffix(const std::filesystem::path& file,
                         const std::vector<std::string>& extensions);

// The files the INPUTs name, in the order given (a folder's in name order), each once:
// - a file whose suffix is one of `extensions` is taken;
// - a `.txt` file is a list, one path a line, relative to the list file's folder (blank lines
//   and lines starting with '#' skipped); a listed path may be a mesh file or a folder;
// - a folder is searched recursively for files with those suffixes, skipping `out_dir`,
//   `.a3dproj` packages, `.bvh` and `.a3d` files and hidden entries.
// Throws a3d::Error (kBadInput) naming the INPUT (the list file and line) that is missing or is
// no mesh; kUsage when nothing at all was found.
std::vector<BatchInput> discover_batch_inputs(const std::vector<std::filesystem::path>& inputs,
                                              const std::filesystem::path& out_dir,
                                              const std::vector<std::string>& extensions);

// An asset: its NAME (the folder OUTDIR/NAME and the files in it) and its input.
struct BatchAsset {
  std::string name;
  std::filesystem::path input;
};

// NAME is the file's stem (the name without its suffix). Names that collide (with each other,
// or with a file the batch writes in OUTDIR) get "-" and the first 8 hex digits of the SHA-256
// of `relative`, and where that is not enough, of the file's whole path as given. Sorted by
// NAME (byte order), which is the order every task and report uses.
std::vector<BatchAsset> batch_asset_names(const std::vector<BatchInput>& inputs,
                                          const std::vector<std::string>& extensions);

// The indices into the sorted assets that task `task` of `tasks` does: i with i % tasks ==
// task. A stable split: an asset's task depends on its place by name, not on the machine.
std::vector<std::size_t> share_of_task(std::size_t assets, int task, int tasks);

// OUTDIR/assets.txt: every asset of the batch with the task that does it, so that --merge
// knows the assets whose task never wrote a report. A header line, then one tab-separated
// `name task input` a line.
std::string assets_list_text(const std::vector<BatchAsset>& assets, int tasks);
// Throws a3d::Error (kBadInput) naming `file` and the line that is malformed.
std::vector<BatchAsset> parse_assets_list(std::string_view text, const std::filesystem::path& file);

// One row of batch.json and batch.csv.
struct BatchRow {
  std::string name;
  std::string status;  // "ok", "failed", "skipped"
  std::string input;   // the path as the batch was given it
  int joints = 0, roots = 0, parts = 0;
  std::string plan;  // the labels' plan (biped, quadruped, other); empty without a rig
  double seconds = 0.0;
  std::string error;  // empty unless failed
};

// The input's size and SHA-256, as report.json's `input` keeps them.
struct BatchInputStamp {
  std::string path;
  std::uintmax_t size = 0;
  std::string sha256;
};
// Throws FileError (kBadInput) when the file cannot be read.
BatchInputStamp stamp_batch_input(const std::filesystem::path& file);

// report.json: status, error, seconds, input {path, size, sha256}, rig (the rig's JSON, as
// `rig --json` prints it; null when there is none), warnings.
nlohmann::ordered_json batch_report_json(const std::string& status, const std::string& error,
                                         double seconds, const BatchInputStamp& input,
                                         nlohmann::ordered_json rig,
                                         const std::vector<std::string>& warnings = {});
// A report read back; nullopt when the file is missing, unreadable or not a report (a
// damaged file counts as no report: the asset is done again).
std::optional<nlohmann::ordered_json> read_batch_report(const std::filesystem::path& file);
// Whether the report says ok for the input as it is now (same SHA-256): the asset is skipped.
bool batch_report_is_current(const nlohmann::ordered_json& report, const BatchInputStamp& now);
// The row a report gives (its status as it says, which a resumed run turns into "skipped").
BatchRow batch_row_from_report(const std::string& name, const nlohmann::ordered_json& report);

// batch.json: {"assets": [row...], "counts": {ok, failed, skipped}, "seconds"} and batch.csv:
// the header `name,status,joints,roots,parts,plan,seconds,error`, one row an asset (fields
// quoted as RFC 4180 has it).
nlohmann::ordered_json batch_summary_json(const std::vector<BatchRow>& rows);
std::string batch_csv_text(const std::vector<BatchRow>& rows);
std::vector<BatchRow> batch_rows_from_json(const nlohmann::ordered_json& summary);
// Equal batches: the same assets with the same fields, ignoring `seconds` and `timings_ms`
// and with `skipped` counted as `ok`.
bool batch_summaries_equal(const nlohmann::ordered_json& a, const nlohmann::ordered_json& b);

// The rows of every asset in OUTDIR/assets.txt from OUTDIR/NAME/report.json; an asset without
// a readable report is `failed` ("no report: its task did not finish"). Throws a3d::Error
// (kBadInput) when assets.txt is missing or damaged.
std::vector<BatchRow> merge_batch_reports(const std::filesystem::path& out_dir);

// Writes OUTDIR/batch.json and OUTDIR/batch.csv (each atomically).
void write_batch_summary(const std::filesystem::path& out_dir, const std::vector<BatchRow>& rows);

// The progress bar a batch shows on a terminal.
struct BatchProgress {
  std::size_t total = 0, done = 0, failed = 0;
  std::size_t timed = 0;       // assets done here (not skipped), whose seconds are
  double timed_seconds = 0.0;  // the estimate of what is left
  int jobs = 1;
  std::string current;  // the assets being rigged, ", " between
};
// "[#####.........................] 12/72, 1 failed, now cow, man, about 1 min 4 s left": 30
// marks for the share done; the time left is the mean time of an asset done here times the
// assets left, over the jobs (none before an asset is done).
std::string batch_progress_line(const BatchProgress& progress);
// "42 s", "3 min 5 s", "2 h 10 min".
std::string batch_duration_text(double seconds);

}  // namespace a3d
