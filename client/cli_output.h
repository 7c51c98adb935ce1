#pragma once
// How the CLI shows things to people: a job's status line, the progress bar, a part of a result
// picked by a dotted path, and values printed as scalars, aligned tables or JSON.

#include <nlohmann/json.hpp>

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace demcal::client {

// j[key] if it is a string, else "".
std::string str(const nlohmann::json& j, const char* key);

// A job's status as the API spells it (OGC API - Processes 1.0); one table both ways.
enum class JobState { accepted, running, successful, failed, dismissed, unknown };
JobState parse_job_state(const std::string& status);
const char* to_string(JobState s);
bool is_final(JobState s);
bool is_final_status(const std::string& status);

// "<id>  <process>  <status>  <progress>%  <message>  (children d/t)"
std::string status_line(const nlohmann::json& status_info);
// Redraws the progress bar in place (carriage return, erase line).
void draw_bar(std::ostream& err, const nlohmann::json& status_info);

// "rows.0.eta_peak" -> r["rows"][0]["eta_peak"]; throws UsageError when absent.
const nlohmann::json& at_path(const nlohmann::json& root, const std::string& path);

// One value for a table cell or a scalar line (5 significant digits for people; --json prints
// every number at full, round-trip precision instead).
std::string cell(const nlohmann::json& v);

// A table for people: named columns in order, one row of scalars each.
struct TextTable {
    std::vector<std::string> columns;
    std::vector<std::vector<nlohmann::json>> rows;
};
// An array of objects (one row each) or a column object (equal-length arrays of scalars, one
// column each: a UCS's curve); nullopt with the reason in *why otherwise.
std::optional<TextTable> as_table(const nlohmann::json& v, std::string* why);
// A sweep's rows: beta_n first, every eta in % (the unit in the header), the child job per row
// (the server's child_jobs). A calibration's history likewise.
TextTable sweep_table(const nlohmann::json& sweep_result);
TextTable calibrate_table(const nlohmann::json& calibrate_result);
void print_table(std::ostream& out, const TextTable& t);
// Scalars bare; with `table` a table (as_table) or a UsageError saying why it is not one;
// otherwise indented JSON.
void print_value(std::ostream& out, const nlohmann::json& v, bool table);

// The few numbers that answer a process (UCS, E, nu; eta, C_p; beta_n ...), as {name: value}.
nlohmann::json key_results(const std::string& process, const nlohmann::json& result);
// Every warning of a result: the unusual-input ones first, the scene's, then the specimen's once.
std::vector<std::string> result_warnings(const nlohmann::json& result);

}  // namespace demcal::client
