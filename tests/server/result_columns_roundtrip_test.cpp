// Every stored result column, through the real HTTP API and the real database: two jobs whose
// (stand-in) results carry a distinct planted value in every numeric and text field the result
// schema declares. For each column of the results table (enumerated from the database, so new
// columns are covered without editing this file) the stored value must be the planted value of
// the document field of the same name — a column filled from its neighbour (s_f from s_f_err)
// holds the wrong planted number and fails. Every column /v1/results can filter on is then queried
// with min_/max_ (or =) between the two jobs' values, which lie in a band of their own for every
// field, so a filter wired to another column returns the wrong jobs.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <iomanip>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "engine/io/embedded_schemas.h"
#include "server/result_columns.h"
#include "server/sqlite_db.h"
#include "server_test_support.h"

namespace brisance::server {
namespace {

using namespace testing;
using nlohmann::json;

// ---------------------------------------------------------------------------------------------
// A result document with a planted value in every scalar field the result schema declares.

struct Leaf {
  std::string pointer;  ///< JSON pointer in the result document
  std::string type;     ///< "number", "integer", "string", "boolean"
  json enum_values;     ///< for strings with an enum
};

json resolve(const json& root, const json& node) {
  if (node.contains("$ref")) {
    const std::string ref = node["$ref"].get<std::string>();  // "#/definitions/x"
    return resolve(root, root.at(json::json_pointer(ref.substr(1))));
  }
  return node;
}

std::set<std::string> types_of(const json& node) {
  std::set<std::string> t;
  if (!node.contains("type")) return t;
  if (node["type"].is_string()) t.insert(node["type"].get<std::string>());
  else
    for (const auto& x : node["type"]) t.insert(x.get<std::string>());
  return t;
}

/// Walks objects (through $ref and every branch of oneOf / anyOf / allOf); arrays are not
/// entered (no column is taken from an array).
void collect_leaves(const json& root, const json& raw, const std::string& at,
                    std::map<std::string, Leaf>& out) {
  const json node = resolve(root, raw);
  for (const char* alt : {"oneOf", "anyOf", "allOf"})
    if (node.contains(alt))
      for (const auto& branch : node[alt]) collect_leaves(root, branch, at, out);
  if (node.contains("properties")) {
    for (const auto& [name, sub] : node["properties"].items())
      collect_leaves(root, sub, at + "/" + name, out);
    return;
  }
  if (at.empty()) return;
  const std::set<std::string> t = types_of(node);
  Leaf leaf{at, "", node.value("enum", json())};
  if (t.count("integer")) leaf.type = "integer";
  else if (t.count("number")) leaf.type = "number";
  else if (t.count("string")) leaf.type = "string";
  else if (t.count("boolean")) leaf.type = "boolean";
  if (leaf.type.empty()) return;  // objects without properties, arrays, null
  // A field declared in several branches keeps its first numeric declaration.
  auto [it, inserted] = out.emplace(at, leaf);
  if (!inserted && it->second.type == "string" && leaf.type != "string") it->second = leaf;
}

/// Field k's planted value for job `which` (0 or 1): numbers in the band [10k, 10k + 10), job 0
/// at 10k + 1.25 (integers 10k + 1), job 1 at 10k + 6.5 (integers 10k + 6), so every field has
/// values no other field has and the band's middle separates the two jobs.
json planted_value(const Leaf& leaf, std::size_t k, int which) {
  const double band = 10.0 * static_cast<double>(k);
  if (leaf.type == "integer") return static_cast<std::int64_t>(band) + (which ? 6 : 1);
  if (leaf.type == "number") return band + (which ? 6.5 : 1.25);
  if (leaf.type == "boolean") return which == 1;
  if (leaf.enum_values.is_array() && !leaf.enum_values.empty())
    return leaf.enum_values[std::min<std::size_t>(which, leaf.enum_values.size() - 1)];
  return "planted " + leaf.pointer + " #" + std::to_string(which);
}

struct PlantedDocument {
  std::vector<Leaf> leaves;  ///< in schema order; index = band
  json doc[2];
};

PlantedDocument planted_documents() {
  const json schema = json::parse(embedded::result_schema_json);
  std::map<std::string, Leaf> by_pointer;
  collect_leaves(schema, schema, "", by_pointer);
  PlantedDocument p;
  for (auto& [ptr, leaf] : by_pointer) p.leaves.push_back(leaf);
  for (int which = 0; which < 2; ++which) {
    p.doc[which] = json::object();
    for (std::size_t k = 0; k < p.leaves.size(); ++k)
      p.doc[which][json::json_pointer(p.leaves[k].pointer)] = planted_value(p.leaves[k], k, which);
  }
  return p;
}

// ---------------------------------------------------------------------------------------------
// Which document field a column must come from.

/// Columns that describe the job, not its result document.
const std::set<std::string> kJobColumns = {"job_id",  "scene_kind", "job_name", "seed",
                                           "spec_hash", "result_json", "created_at"};
/// Columns whose name is not their field's: the only exceptions to the naming rule below.
const std::map<std::string, std::string> kRenamedColumns = {{"fragment_count", "/fragments/count"}};

/// The field a column is named after: among the schema's fields whose path segments, joined by
/// '_' from some segment to the end, spell the column name, the shallowest one ("alpha" is
/// /fit/alpha, not /regions/fine/alpha; "fit_selected" is /fit/selected). Empty when no field or
/// two equally shallow fields match (then the column belongs in kRenamedColumns).
std::string field_named_by(const std::string& column, const std::vector<Leaf>& leaves) {
  if (auto it = kRenamedColumns.find(column); it != kRenamedColumns.end()) return it->second;
  std::string best;
  int best_depth = 1 << 30, ties = 0;
  for (const Leaf& leaf : leaves) {
    std::vector<std::string> seg;
    std::stringstream ss(leaf.pointer.substr(1));
    for (std::string s; std::getline(ss, s, '/');) seg.push_back(s);
    for (std::size_t from = 0; from < seg.size(); ++from) {
      std::string joined;
      for (std::size_t q = from; q < seg.size(); ++q) joined += (q > from ? "_" : "") + seg[q];
      if (joined != column) continue;
      const int depth = static_cast<int>(seg.size());
      if (depth < best_depth) best = leaf.pointer, best_depth = depth, ties = 0;
      else if (depth == best_depth) ++ties;
    }
  }
  return ties ? "" : best;
}

// ---------------------------------------------------------------------------------------------

struct StoredColumn {
  std::string name, type;  ///< declared SQL type: INTEGER, REAL, TEXT
};

std::vector<StoredColumn> results_table_columns(Connection& db) {
  std::vector<StoredColumn> cols;
  auto st = db.prepare("PRAGMA table_info(results)");
  while (st.step()) cols.push_back({st.text(1), st.text(2)});
  return cols;
}

/// The stored value of each column for each job (ordered by job id), as JSON.
std::vector<std::map<std::string, json>> stored_rows(Connection& db,
                                                     const std::vector<StoredColumn>& cols) {
  std::string sql = "SELECT ";
  for (std::size_t c = 0; c < cols.size(); ++c) sql += (c ? ", " : "") + cols[c].name;
  sql += " FROM results ORDER BY job_id";
  auto st = db.prepare(sql);
  std::vector<std::map<std::string, json>> rows;
  while (st.step()) {
    std::map<std::string, json> row;
    for (int c = 0; c < static_cast<int>(cols.size()); ++c) {
      const std::string& t = cols[c].type;
      if (st.is_null(c)) row[cols[c].name] = nullptr;
      else if (t == "INTEGER") row[cols[c].name] = st.int64(c);
      else if (t == "REAL") row[cols[c].name] = st.real(c);
      else row[cols[c].name] = st.text(c);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::int64_t submit(httplib::Client& c, const json& job) {
  auto res = c.Post("/v1/jobs", job.dump(), "application/json");
  EXPECT_TRUE(res) << httplib::to_string(res.error());
  if (!res) return 0;
  EXPECT_EQ(res->status, 202) << res->body;
  const json body = json::parse(res->body, nullptr, false);
  return body.contains("id") ? body["id"].get<std::int64_t>() : 0;
}

std::vector<std::int64_t> ids_of(const json& answer) {
  std::vector<std::int64_t> ids;
  if (answer.contains("results"))
    for (const auto& r : answer["results"]) ids.push_back(r["job_id"].get<std::int64_t>());
  return ids;
}

std::string percent_encoded(const std::string& text) {
  std::ostringstream o;
  for (unsigned char ch : text) {
    if (std::isalnum(ch) || ch == '-' || ch == '_' || ch == '.') o << ch;
    else o << '%' << std::uppercase << std::hex << std::setw(2) << std::setfill('0') << int(ch);
  }
  return o.str();
}

std::string number_text(double v) {
  std::ostringstream o;
  o.precision(17);
  o << v;
  return o.str();
}

/// A real server whose stand-in simulation returns planted document 0 for the job of seed 1 and
/// document 1 for seed 2; both jobs run to success, and their stored rows are read back.
class ResultColumnsRoundTrip : public ::testing::Test {
 protected:
  void SetUp() override {
    EngineHooks hooks = fake_engine();
    hooks.run = [this](const json& job, const RunControl&) {
      return planted.doc[job.at("seed").get<int>() - 1];
    };
    srv = std::make_unique<TestServer>(dir.file("s.db"), hooks);
    c = srv->client();
    id[0] = submit(*c, small_job(1));
    id[1] = submit(*c, small_job(2));
    ASSERT_TRUE(eventually([&] {
      return job_state(*c, id[0]) == "succeeded" && job_state(*c, id[1]) == "succeeded";
    }));
    db = std::make_unique<Connection>(dir.file("s.db"), false, 5000);
    cols = results_table_columns(*db);
    rows = stored_rows(*db, cols);
    ASSERT_EQ(rows.size(), 2u);
  }

  const PlantedDocument planted = planted_documents();
  TempDir dir;
  std::unique_ptr<TestServer> srv;
  std::unique_ptr<httplib::Client> c;
  std::int64_t id[2] = {0, 0};
  std::unique_ptr<Connection> db;
  std::vector<StoredColumn> cols;
  std::vector<std::map<std::string, json>> rows;
};

TEST_F(ResultColumnsRoundTrip, EveryStoredColumnHoldsItsOwnPlantedValue) {
  ASSERT_GT(planted.leaves.size(), 20u);
  const json http_rows = get_json(*c, "/v1/results?order=id&limit=10")["results"];
  ASSERT_EQ(http_rows.size(), 2u);

  std::size_t result_columns = 0;
  std::string checked;
  for (const StoredColumn& col : cols) {
    SCOPED_TRACE("column " + col.name);
    if (kJobColumns.count(col.name)) continue;
    ++result_columns;
    for (int which = 0; which < 2; ++which) {
      const json& doc = planted.doc[which];
      const json stored = rows[which].at(col.name);
      json want;
      std::string source;
      if (col.name == "particle_steps" && !doc.contains(json::json_pointer("/timing/particle_steps"))) {
        // Not a document field: derived as particle_steps_per_s × wall_s when absent.
        source = "/timing/particle_steps_per_s × /timing/wall_s";
        want = doc.at(json::json_pointer("/timing/particle_steps_per_s")).get<double>() *
               doc.at(json::json_pointer("/timing/wall_s")).get<double>();
      } else {
        source = field_named_by(col.name, planted.leaves);
        ASSERT_FALSE(source.empty())
            << "no result-schema field is named like column " << col.name
            << " (or two are): declare the field in schemas/result.schema.json or add the "
               "column to kRenamedColumns";
        want = doc.at(json::json_pointer(source));
      }
      if (which == 0) checked += " " + col.name + "←" + source;
      if (want.is_number() && stored.is_number())
        EXPECT_NEAR(stored.get<double>(), want.get<double>(), 1e-12 * std::abs(want.get<double>()))
            << "job " << which << ": column " << col.name << " should hold " << source;
      else
        EXPECT_EQ(stored, want) << "job " << which << ": column " << col.name << " should hold "
                                << source;
      // What /v1/results shows of the row is the stored value.
      if (http_rows[which].contains(col.name)) {
        EXPECT_EQ(http_rows[which][col.name], stored) << "job " << which << " over HTTP";
      }
    }
  }
  std::printf("%zu result columns checked:%s\n", result_columns, checked.c_str());
  // The fit columns, at least.
  for (const char* must : {"alpha", "alpha_err", "beta", "beta_err", "s_f", "s_f_err", "s_i",
                           "s_i_err", "s_b", "s_b_err"})
    EXPECT_TRUE(std::any_of(cols.begin(), cols.end(), [&](const auto& x) { return x.name == must; }))
        << must;
  EXPECT_GE(result_columns, 10u);
}

TEST_F(ResultColumnsRoundTrip, EveryQueryableColumnFiltersAndOrdersOnItsOwnValues) {
  const std::vector<std::int64_t> first{id[0]}, second{id[1]}, both{id[0], id[1]},
      reversed{id[1], id[0]};

  for (const ResultColumnInfo& col : result_query_columns()) {
    const std::string q = col.query_name;
    SCOPED_TRACE("query parameter " + q + " (column " + col.sql_name + ")");
    const json a = rows[0].at(col.sql_name), b = rows[1].at(col.sql_name);
    ASSERT_FALSE(a.is_null()) << "nothing planted reaches column " << col.sql_name;
    if (col.type == ColumnType::text) {
      const std::vector<std::int64_t> want_a = a == b ? both : first;
      EXPECT_EQ(ids_of(get_json(*c, "/v1/results?" + q + "=" + percent_encoded(a.get<std::string>()))),
                want_a);
      continue;
    }
    if (q == "created") continue;  // the clock's value, not the document's
    ASSERT_NE(a, b) << "the two jobs should differ in " << col.sql_name;
    const bool a_first = a.get<double>() < b.get<double>();
    const std::vector<std::int64_t> lower = a_first ? first : second, upper = a_first ? second : first;
    const double mid = 0.5 * (a.get<double>() + b.get<double>());
    // Integer parameters take integers: the next one above the middle for min_, below for max_.
    const bool integer = col.type == ColumnType::integer;
    const std::string min_text =
        integer ? std::to_string(static_cast<std::int64_t>(std::ceil(mid))) : number_text(mid);
    const std::string max_text =
        integer ? std::to_string(static_cast<std::int64_t>(std::floor(mid))) : number_text(mid);
    EXPECT_EQ(ids_of(get_json(*c, "/v1/results?min_" + q + "=" + min_text)), upper) << "min_" << q;
    EXPECT_EQ(ids_of(get_json(*c, "/v1/results?max_" + q + "=" + max_text)), lower) << "max_" << q;
    EXPECT_EQ(ids_of(get_json(*c, "/v1/results?order=" + q)), a_first ? both : reversed);
    EXPECT_EQ(ids_of(get_json(*c, "/v1/results?order=-" + q)), a_first ? reversed : both);
  }
}

}  // namespace
}  // namespace brisance::server
