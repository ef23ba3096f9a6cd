#include "app/document/batch.h"

#include "engine/error.h"
#include "engine/file_io.h"
#include "engine/lowercase.h"
#include "engine/sha256.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

namespace a3d {
namespace {

Error bad_input(const std::string& what) {
  return Error(ErrorKind::kBadInput, what);
}

bool hidden(const std::filesystem::path& entry) {
  const std::string name = entry.filename().string();
  return !name.empty() && name[0] == '.';
}

// The files the batch itself writes in OUTDIR: no asset may be called so.
const std::set<std::string>& outdir_file_names() {
  static const std::set<std::string> names = {"assets.txt", "batch.json", "batch.csv",
                                              "batch.sbatch", "merge.sbatch"};
  return names;
}

std::filesystem::path canonical_or_as_is(const std::filesystem::path& path) {
  std::error_code error;
  std::filesystem::path canonical = std::filesystem::weakly_canonical(path, error);
  return error ? std::filesystem::absolute(path).lexically_normal() : canonical;
}

struct Discovery {
  const std::vector<std::string>& extensions;
  std::filesystem::path out_dir;  // canonical
  std::vector<BatchInput> found;
  std::set<std::filesystem::path> seen;  // canonical paths: each file once

  void take(const std::filesystem::path& file, std::string relative) {
    if (seen.insert(canonical_or_as_is(file)).second) found.push_back({file, std::move(relative)});
  }

  // A folder's mesh files, in the order of their paths below it.
  void search(const std::filesystem::path& folder, const std::string& prefix,
              const std::string& shown) {
    std::vector<std::pair<std::string, std::filesystem::path>> files;
    std::error_code error;
    std::filesystem::recursive_directory_iterator it(
        folder, std::filesystem::directory_options::skip_permission_denied, error);
    if (error) throw bad_input(shown + ": cannot read the folder: " + error.message());
    for (const std::filesystem::recursive_directory_iterator end; it != end; it.increment(error)) {
      if (error) throw bad_input(shown + ": cannot read the folder: " + error.message());
      const std::filesystem::path& path = it->path();
      const std::string name_lower = lowercase(path.filename().string());
      std::error_code type_error;
      const bool is_folder = it->is_directory(type_error);
      if (hidden(path) || (is_folder && (name_lower.ends_with(".a3dproj") ||
                                         canonical_or_as_is(path) == out_dir))) {
        if (is_folder) it.disable_recursion_pending();
        continue;
      }
      if (is_folder || name_lower.ends_with(".bvh") || name_lower.ends_with(".a3d")) continue;
      if (batch_suffix(path, extensions).empty()) continue;
      files.push_back({prefix + path.lexically_relative(folder).generic_string(), path});
    }
    std::sort(files.begin(), files.end());
    for (auto& [relative, path] : files) take(path, relative);
  }

  void list(const std::filesystem::path& list_file) {
    std::string text;
    try {
      text = read_file(list_file);
    } catch (const FileError& error) {
      throw bad_input(list_file.string() + ": " + error.problem());
    }
    std::istringstream lines(text);
    std::string line;
    for (int number = 1; std::getline(lines, line); ++number) {
      const std::size_t first = line.find_first_not_of(" \t\r");
      if (first == std::string::npos || line[first] == '#') continue;
      const std::size_t last = line.find_last_not_of(" \t\r");
      const std::string entry = line.substr(first, last - first + 1);
      const std::filesystem::path path = list_file.parent_path() / entry;
      const std::string where = list_file.string() + ":" + std::to_string(number) + ": ";
      std::error_code error;
      if (std::filesystem::is_directory(path, error)) {
        search(path, entry + (entry.ends_with('/') ? "" : "/"), where + entry);
      } else if (!std::filesystem::exists(path, error)) {
        throw bad_input(where + "no such file or folder '" + entry + "'");
      } else if (batch_suffix(path, extensions).empty()) {
        throw bad_input(where + "'" + entry + "' is not a mesh file Animate3D reads");
      } else {
        take(path, entry);
      }
    }
  }
};

std::string known_suffixes(const std::vector<std::string>& extensions) {
  std::string text;
  for (const std::string& extension : extensions)
    text.append(text.empty() ? "" : " ").append(extension);
  return text;
}

}  // namespace

std::string batch_suffix(const std::filesystem::path& file,
                         const std::vector<std::string>& extensions) {
  const std::string name = lowercase(file.filename().string());
  std::string best;
  for (const std::string& extension : extensions)
    if (name.size() > extension.size() && name.ends_with(lowercase(extension)) &&
        extension.size() > best.size())
      best = extension;
  return best;
}

std::vector<BatchInput> discover_batch_inputs(const std::vector<std::filesystem::path>& inputs,
                                              const std::filesystem::path& out_dir,
                                              const std::vector<std::string>& extensions) {
  Discovery discovery{extensions, canonical_or_as_is(out_dir), {}, {}};
  for (const std::filesystem::path& input : inputs) {
    std::error_code error;
    const std::string shown = input.string();
    if (std::filesystem::is_directory(input, error)) {
      // The batch's own outputs (NAME.glb) are no inputs.
      const std::filesystem::path canonical = canonical_or_as_is(input);
      const auto [out_end, in_end] = std::mismatch(
          discovery.out_dir.begin(), discovery.out_dir.end(), canonical.begin(), canonical.end());
      if (out_end == discovery.out_dir.end())
        throw Error(ErrorKind::kUsage, shown + ": the folder is the output folder -o or inside it");
      if (lowercase(input.filename().string()).ends_with(".a3dproj"))
        throw bad_input(shown + ": a project package; batch takes meshes and folders of them");
      discovery.search(input, "", shown);
    } else if (!std::filesystem::exists(input, error)) {
      throw bad_input(shown + ": no such file or folder");
    } else if (!batch_suffix(input, extensions).empty()) {
      discovery.take(input, input.generic_string());
    } else if (lowercase(input.extension().string()) == ".txt") {
      discovery.list(input);
    } else {
      throw bad_input(shown + ": neither a mesh file Animate3D reads (" +
                      known_suffixes(extensions) + "), a folder nor a .txt list of paths");
    }
  }
  if (discovery.found.empty()) {
    std::string named;
    for (const std::filesystem::path& input : inputs)
      named.append(named.empty() ? "" : ", ").append(input.string());
    throw bad_input(named + ": no mesh files (" + known_suffixes(extensions) + ") found");
  }
  return std::move(discovery.found);
}

std::vector<BatchAsset> batch_asset_names(const std::vector<BatchInput>& inputs,
                                          const std::vector<std::string>& extensions) {
  std::vector<BatchAsset> assets;
  std::vector<std::string> stems;
  for (const BatchInput& input : inputs) {
    const std::string file_name = input.file.filename().string();
    stems.push_back(
        file_name.substr(0, file_name.size() - batch_suffix(input.file, extensions).size()));
    assets.push_back({stems.back(), input.file});
  }
  // Each round suffixes the names still shared (or reserved) with a hash of a longer key.
  const auto collisions = [&] {
    std::map<std::string, int> count;
    for (const BatchAsset& asset : assets) ++count[asset.name];
    std::vector<bool> clash(assets.size());
    for (std::size_t i = 0; i < assets.size(); ++i)
      clash[i] = count[assets[i].name] > 1 || outdir_file_names().contains(assets[i].name);
    return clash;
  };
  for (int round = 0; round < 2; ++round) {
    const std::vector<bool> clash = collisions();
    for (std::size_t i = 0; i < assets.size(); ++i)
      if (clash[i]) {
        const std::string key = round == 0 ? inputs[i].relative : inputs[i].file.generic_string();
        assets[i].name = stems[i] + "-" + sha256_hex(key).substr(0, 8);
      }
  }
  const std::vector<bool> clash = collisions();
  for (std::size_t i = 0; i < assets.size(); ++i)
    if (clash[i])
      throw bad_input(inputs[i].file.string() + ": its name '" + assets[i].name +
                      "' is another input's too, even with its path's hash");
  std::sort(assets.begin(), assets.end(),
            [](const BatchAsset& a, const BatchAsset& b) { return a.name < b.name; });
  return assets;
}

std::vector<std::size_t> share_of_task(std::size_t assets, int task, int tasks) {
  if (tasks < 1 || task < 0 || task >= tasks)
    throw Error(ErrorKind::kUsage, "--task must be from 0 to --tasks - 1");
  std::vector<std::size_t> share;
  for (std::size_t i = std::size_t(task); i < assets; i += std::size_t(tasks)) share.push_back(i);
  return share;
}

std::string assets_list_text(const std::vector<BatchAsset>& assets, int tasks) {
  std::string text = "# animate3d batch, " + std::to_string(tasks) +
                     (tasks == 1 ? " task" : " tasks") + ": name, task, input (tab-separated)\n";
  for (std::size_t i = 0; i < assets.size(); ++i)
    text.append(assets[i].name)
        .append("\t")
        .append(std::to_string(i % std::size_t(tasks)))
        .append("\t")
        .append(assets[i].input.string())
        .append("\n");
  return text;
}

std::vector<BatchAsset> parse_assets_list(std::string_view text,
                                          const std::filesystem::path& file) {
  std::vector<BatchAsset> assets;
  std::size_t start = 0;
  for (int number = 1; start < text.size(); ++number) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(start, end - start);
    start = end + 1;
    if (line.empty() || line[0] == '#') continue;
    const std::string where = file.string() + ":" + std::to_string(number) + ": ";
    const std::size_t tab1 = line.find('\t');
    const std::size_t tab2 = tab1 == std::string_view::npos ? tab1 : line.find('\t', tab1 + 1);
    if (tab2 == std::string_view::npos)
      throw bad_input(where + "expected three tab-separated fields: name, task, input");
    const std::string_view name = line.substr(0, tab1);
    const std::string_view task = line.substr(tab1 + 1, tab2 - tab1 - 1);
    int value = -1;
    const auto [end_of_number, problem] =
        std::from_chars(task.data(), task.data() + task.size(), value);
    if (name.empty() || name.find('/') != std::string_view::npos || name == "." || name == "..")
      throw bad_input(where + "'" + std::string(name) + "' is no asset name");
    if (problem != std::errc() || end_of_number != task.data() + task.size() || value < 0)
      throw bad_input(where + "the task '" + std::string(task) + "' is not a number");
    assets.push_back({std::string(name), std::string(line.substr(tab2 + 1))});
  }
  return assets;
}

BatchInputStamp stamp_batch_input(const std::filesystem::path& file) {
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(file, error);
  if (error) throw FileError(file, error.message(), ErrorKind::kBadInput);
  return {file.string(), size, sha256_file_hex(file)};
}

nlohmann::ordered_json batch_report_json(const std::string& status, const std::string& error,
                                         double seconds, const BatchInputStamp& input,
                                         nlohmann::ordered_json rig,
                                         const std::vector<std::string>& warnings) {
  return {{"status", status},
          {"error", error},
          {"seconds", std::round(seconds * 1000.0) / 1000.0},
          {"input", {{"path", input.path}, {"size", input.size}, {"sha256", input.sha256}}},
          {"rig", std::move(rig)},
          {"warnings", warnings}};
}

std::optional<nlohmann::ordered_json> read_batch_report(const std::filesystem::path& file) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) return std::nullopt;
  try {
    nlohmann::ordered_json report = nlohmann::ordered_json::parse(read_file(file));
    if (!report.is_object() || !report.contains("status") || !report["status"].is_string() ||
        !report.contains("input") || !report["input"].is_object())
      return std::nullopt;
    return report;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

bool batch_report_is_current(const nlohmann::ordered_json& report, const BatchInputStamp& now) {
  const auto& input = report["input"];
  return report["status"] == "ok" && input.contains("sha256") && input["sha256"] == now.sha256 &&
         input.contains("size") && input["size"] == now.size;
}

namespace {

template <typename T>
T field_or(const nlohmann::ordered_json& object, const char* key, T fallback) {
  if (!object.is_object() || !object.contains(key)) return fallback;
  const nlohmann::ordered_json& value = object[key];
  if constexpr (std::is_same_v<T, std::string>) {
    return value.is_string() ? value.get<std::string>() : fallback;
  } else {
    return value.is_number() ? value.get<T>() : fallback;
  }
}

}  // namespace

BatchRow batch_row_from_report(const std::string& name, const nlohmann::ordered_json& report) {
  BatchRow row;
  row.name = name;
  row.status = field_or<std::string>(report, "status", "failed");
  row.input = report.contains("input") ? field_or<std::string>(report["input"], "path", "") : "";
  row.seconds = field_or<double>(report, "seconds", 0.0);
  row.error = field_or<std::string>(report, "error", "");
  if (report.contains("rig") && report["rig"].is_object()) {
    const nlohmann::ordered_json& rig = report["rig"];
    if (rig.contains("counts")) {
      row.joints = field_or<int>(rig["counts"], "joints", 0);
      row.roots = field_or<int>(rig["counts"], "roots", 0);
      row.parts = field_or<int>(rig["counts"], "parts", 0);
    }
    if (rig.contains("labels")) row.plan = field_or<std::string>(rig["labels"], "plan", "");
  }
  return row;
}

nlohmann::ordered_json batch_summary_json(const std::vector<BatchRow>& rows) {
  nlohmann::ordered_json assets = nlohmann::ordered_json::array();
  int ok = 0, failed = 0, skipped = 0;
  double seconds = 0.0;
  for (const BatchRow& row : rows) {
    assets.push_back({{"name", row.name},
                      {"status", row.status},
                      {"input", row.input},
                      {"joints", row.joints},
                      {"roots", row.roots},
                      {"parts", row.parts},
                      {"plan", row.plan},
                      {"seconds", std::round(row.seconds * 1000.0) / 1000.0},
                      {"error", row.error}});
    (row.status == "ok" ? ok : row.status == "skipped" ? skipped : failed) += 1;
    seconds += row.seconds;
  }
  return {{"assets", std::move(assets)},
          {"counts", {{"ok", ok}, {"failed", failed}, {"skipped", skipped}}},
          {"seconds", std::round(seconds * 1000.0) / 1000.0}};
}

namespace {

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted.push_back('"');
    quoted.push_back(c);
  }
  return quoted + "\"";
}

}  // namespace

std::string batch_csv_text(const std::vector<BatchRow>& rows) {
  std::string text = "name,status,joints,roots,parts,plan,seconds,error\n";
  for (const BatchRow& row : rows) {
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%.3f", row.seconds);
    text.append(csv_field(row.name))
        .append(",")
        .append(row.status)
        .append(",")
        .append(std::to_string(row.joints))
        .append(",")
        .append(std::to_string(row.roots))
        .append(",")
        .append(std::to_string(row.parts))
        .append(",")
        .append(csv_field(row.plan))
        .append(",")
        .append(seconds)
        .append(",")
        .append(csv_field(row.error))
        .append("\n");
  }
  return text;
}

std::vector<BatchRow> batch_rows_from_json(const nlohmann::ordered_json& summary) {
  std::vector<BatchRow> rows;
  if (!summary.is_object() || !summary.contains("assets") || !summary["assets"].is_array())
    return rows;
  for (const nlohmann::ordered_json& asset : summary["assets"]) {
    BatchRow row;
    row.name = field_or<std::string>(asset, "name", "");
    row.status = field_or<std::string>(asset, "status", "");
    row.input = field_or<std::string>(asset, "input", "");
    row.joints = field_or<int>(asset, "joints", 0);
    row.roots = field_or<int>(asset, "roots", 0);
    row.parts = field_or<int>(asset, "parts", 0);
    row.plan = field_or<std::string>(asset, "plan", "");
    row.seconds = field_or<double>(asset, "seconds", 0.0);
    row.error = field_or<std::string>(asset, "error", "");
    rows.push_back(std::move(row));
  }
  return rows;
}

namespace {

// The summary as equality sees it: no times, `skipped` read as `ok`.
nlohmann::ordered_json comparable(nlohmann::ordered_json value) {
  if (value.is_object()) {
    value.erase("seconds");
    value.erase("timings_ms");
    for (auto& [key, item] : value.items()) item = comparable(item);
    if (value.contains("status") && value["status"] == "skipped") value["status"] = "ok";
    if (value.contains("skipped") && value.contains("ok") && value["ok"].is_number() &&
        value["skipped"].is_number()) {
      value["ok"] = value["ok"].get<int>() + value["skipped"].get<int>();
      value["skipped"] = 0;
    }
  } else if (value.is_array()) {
    for (auto& item : value) item = comparable(item);
  }
  return value;
}

}  // namespace

bool batch_summaries_equal(const nlohmann::ordered_json& a, const nlohmann::ordered_json& b) {
  return comparable(a) == comparable(b);
}

std::vector<BatchRow> merge_batch_reports(const std::filesystem::path& out_dir) {
  const std::filesystem::path list = out_dir / "assets.txt";
  std::string text;
  try {
    text = read_file(list);
  } catch (const FileError& error) {
    throw bad_input(list.string() + ": " + error.problem() +
                    " (is it the -o folder of `animate3d batch`?)");
  }
  std::vector<BatchRow> rows;
  for (const BatchAsset& asset : parse_assets_list(text, list)) {
    if (const auto report = read_batch_report(out_dir / asset.name / "report.json")) {
      rows.push_back(batch_row_from_report(asset.name, *report));
    } else {
      BatchRow row;
      row.name = asset.name;
      row.status = "failed";
      row.input = asset.input.string();
      row.error = "no report: its task did not finish";
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

void write_batch_summary(const std::filesystem::path& out_dir, const std::vector<BatchRow>& rows) {
  write_file_atomically(out_dir / "batch.json", batch_summary_json(rows).dump(2) + "\n");
  write_file_atomically(out_dir / "batch.csv", batch_csv_text(rows));
}

std::string batch_duration_text(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  if (s < 60) return std::to_string(s) + " s";
  if (s < 3600) return std::to_string(s / 60) + " min " + std::to_string(s % 60) + " s";
  return std::to_string(s / 3600) + " h " + std::to_string(s / 60 % 60) + " min";
}

std::string batch_progress_line(const BatchProgress& p) {
  constexpr std::size_t kWidth = 30;
  const std::size_t filled = p.total ? std::min(kWidth, p.done * kWidth / p.total) : kWidth;
  std::string line = "[";
  line.append(filled, '#').append(kWidth - filled, '.');
  line.append("] ").append(std::to_string(p.done)).append("/").append(std::to_string(p.total));
  if (p.failed) line.append(", ").append(std::to_string(p.failed)).append(" failed");
  if (!p.current.empty()) line.append(", now ").append(p.current);
  const std::size_t left = p.total > p.done ? p.total - p.done : 0;
  if (p.timed > 0 && left > 0) {
    const double each = p.timed_seconds / double(p.timed);
    const std::size_t side_by_side = std::max<std::size_t>(1, std::min(std::size_t(p.jobs), left));
    line.append(", about ")
        .append(batch_duration_text(each * double(left) / double(side_by_side)))
        .append(" left");
  }
  return line;
}

}  // namespace a3d
