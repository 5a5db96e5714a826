#include "sweep/results_table.hpp"

#include <cmath>
#include <cstdio>
#include <map>

namespace bb::sweep {
namespace {

using json = nlohmann::json;

std::string cell(const json& v) {
  std::string s;
  if (v.is_null()) return "";
  if (v.is_string()) s = v.get<std::string>();
  else if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  else if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  else if (v.is_number_float()) return v.dump();  // the shortest text that reads back as the same double
  else s = v.dump();
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' || c == '\r' ? ' ' : c);
  return q + "\"";
}

// every scalar of a summary, nested keys joined by dots (arrays and the config echo left out)
void flatten(const json& j, const std::string& prefix, std::vector<std::pair<std::string, json>>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (prefix.empty() && (it.key() == "config" || it.key() == "command_line" || it.key() == "files")) continue;
    if (it->is_object()) flatten(*it, key, out);
    else if (!it->is_array()) out.emplace_back(key, *it);
  }
}

}  // namespace

json record_json(const Run& run, const RunRecord& record) {
  json axes = json::object();
  for (const auto& [k, v] : run.axis_values) axes[k] = v;
  json best = nullptr;
  if (record.summary.is_object()) {
    for (const char* key : {"best_cost", "cost"})
      if (record.summary.contains(key) && record.summary[key].is_number()) {
        best = record.summary[key];
        break;
      }
  }
  return {{"id", run.id},          {"status", record.status},   {"error", record.error},
          {"method", run.method->label}, {"command", run.method->command}, {"task", run.task},
          {"crossings", run.crossings < 0 ? json(nullptr) : json(run.crossings)}, {"repeat", run.repeat},
          {"axes", axes},          {"best_cost", best},         {"seconds", record.seconds},
          {"exit_code", record.exit_code}, {"summary", record.summary}};
}

std::string results_csv(const std::vector<Run>& runs, const std::vector<std::optional<json>>& records,
                        const std::vector<std::string>& axis_keys) {
  std::vector<std::string> fixed{"id", "status", "error", "method", "task", "crossings", "repeat"};
  std::vector<std::string> summary_keys;
  std::map<std::string, bool> known;
  std::vector<std::vector<std::pair<std::string, json>>> flat(runs.size());
  for (size_t i = 0; i < runs.size(); ++i) {
    if (!records[i] || !(*records[i])["summary"].is_object()) continue;
    flatten((*records[i])["summary"], "", flat[i]);
    for (const auto& [k, v] : flat[i])
      if (!known[k]) known[k] = true, summary_keys.push_back(k);
  }
  std::string out;
  auto header = fixed;
  for (const auto& k : axis_keys) header.push_back(k);
  header.push_back("best_cost");
  header.push_back("seconds");
  for (const auto& k : summary_keys) header.push_back("summary." + k);
  for (size_t i = 0; i < header.size(); ++i) out += (i ? "," : "") + cell(header[i]);
  out += "\n";
  for (size_t i = 0; i < runs.size(); ++i) {
    if (!records[i]) continue;
    const json& r = *records[i];
    std::vector<std::string> row;
    for (const auto& k : fixed) row.push_back(cell(r[k]));
    for (const auto& k : axis_keys) row.push_back(r["axes"].contains(k) ? cell(r["axes"][k]) : "");
    row.push_back(cell(r["best_cost"]));
    row.push_back(cell(r["seconds"]));
    std::map<std::string, const json*> values;
    for (const auto& [k, v] : flat[i]) values[k] = &v;
    for (const auto& k : summary_keys) row.push_back(values.count(k) ? cell(*values[k]) : "");
    for (size_t c = 0; c < row.size(); ++c) out += (c ? "," : "") + row[c];
    out += "\n";
  }
  return out;
}

}  // namespace bb::sweep
