// The one parser of the fit options: the command line, the service's query and a job's analysis
// object give the same FitOptions, and refuse the same values naming the option as spelled.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/analysis/fit_cli.h"
#include "engine/analysis/fit_options.h"
#include "engine/common/error.h"
#include "tests/analysis/fixtures.h"

namespace brisance::analysis {
namespace {

using nlohmann::json;

void expect_same(const FitOptions& a, const FitOptions& b) {
  EXPECT_EQ(a.fine_mm, b.fine_mm);
  EXPECT_EQ(a.inter_mm, b.inter_mm);
  EXPECT_EQ(a.regions, b.regions);
  EXPECT_EQ(a.table_e_mm, b.table_e_mm);
  EXPECT_EQ(a.drop_rows_mm, b.drop_rows_mm);
  EXPECT_EQ(a.x_min_mm, b.x_min_mm);
  EXPECT_EQ(a.law, b.law);
}

TEST(FitOptions, TextAndJsonFormsAgree) {
  FitOptions text;
  for (const auto& [name, value] :
       std::vector<std::pair<std::string, std::string>>{{"fine", "0:0.5"},
                                                        {"inter", "0.5:20"},
                                                        {"regions", "3"},
                                                        {"table_e", "none"},
                                                        {"drop_row", "18"},
                                                        {"drop_row", "0.04"},
                                                        {"x_min", "0.1"},
                                                        {"law", "eq3_2"}})
    ASSERT_TRUE(set_fit_option(text, name, value, name));
  const FitOptions from_json = fit_options_from_json(
      json::parse(R"({"fine_mm":[0,0.5],"inter_mm":[0.5,20],"regions":3,"table_e_mm":null,
                      "drop_rows_mm":[18,0.04],"x_min_mm":0.1,"fit":"eq3_2","bands_mm":[30]})"),
      "/analysis");
  expect_same(text, from_json);
  EXPECT_EQ(text.regions, 3);
  EXPECT_FALSE(text.table_e_mm.has_value());
  EXPECT_EQ(text.drop_rows_mm, (std::vector<double>{18, 0.04}));

  // Absent keys keep the defaults of FitOptions (Table E 0.25:2, two regions, auto law).
  expect_same(fit_options_from_json(json::object(), "/analysis"), FitOptions{});
  FitOptions table_e;
  ASSERT_TRUE(set_fit_option(table_e, "table_e", "0.1:1", "--table-e"));
  EXPECT_EQ(table_e.table_e_mm, std::make_pair(0.1, 1.0));
  EXPECT_FALSE(set_fit_option(table_e, "bogus", "1", "--bogus"));
  EXPECT_FALSE(is_fit_option("kind"));
  EXPECT_TRUE(is_fit_option("drop_row"));
}

TEST(FitOptions, BadValuesAreRefusedNamingTheOptionAsSpelled) {
  struct Case {
    const char* name;
    const char* value;
  };
  for (const Case c : {Case{"fine", "1"}, Case{"fine", "2:1"}, Case{"inter", "a:b"},
                       Case{"regions", "0"}, Case{"regions", "4"}, Case{"regions", "two"},
                       Case{"table_e", "2:1"}, Case{"drop_row", "-1"}, Case{"drop_row", "x"},
                       Case{"x_min", "0"}, Case{"law", "eq4"}}) {
    FitOptions o;
    const std::string shown = std::string("--") + c.name;
    try {
      set_fit_option(o, c.name, c.value, shown);
      ADD_FAILURE() << c.name << "=" << c.value << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.pointer(), shown);
      EXPECT_NE(std::string(e.what()).find(shown), std::string::npos) << e.what();
    }
  }
  for (const char* bad : {R"({"regions":4})", R"({"regions":1.5})", R"({"fine_mm":[2,1]})",
                          R"({"table_e_mm":"none"})", R"({"drop_rows_mm":[0]})",
                          R"({"drop_rows_mm":18})", R"({"x_min_mm":-1})", R"({"fit":"eq4"})"}) {
    try {
      fit_options_from_json(json::parse(bad), "/analysis");
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      const std::string key = json::parse(bad).begin().key();
      EXPECT_EQ(e.pointer().rfind("/analysis/" + key, 0), 0u) << bad << " → " << e.pointer();
    }
  }
}

// The command line's result is the library's result with the same options from JSON: the CLI
// adds no parsing of its own.
TEST(FitOptions, TheCommandLineFitsWithTheSharedOptions) {
  const std::string file = testing::fixture_dir() + "/E1_12gm.csv";
  std::ostringstream out, err;
  ASSERT_EQ(run_fit_command({file, "--kind", "sieve", "--json", "--regions", "3", "--table-e",
                             "none", "--drop-row", "18", "--law", "none"},
                            out, err),
            0)
      << err.str();
  std::ifstream in(file);
  std::stringstream csv;
  csv << in.rdbuf();
  const json direct = fit_sieve_text(
      csv.str(), fit_options_from_json(json::parse(R"({"regions":3,"table_e_mm":null,
                                                       "drop_rows_mm":[18],"fit":"none"})"),
                                       ""));
  const json cli = json::parse(out.str());
  EXPECT_EQ(cli, direct);
  EXPECT_EQ(cli["sieve"]["dropped_rows"].size(), 1u);
  EXPECT_TRUE(cli["regions"].contains("boulders"));
}

}  // namespace
}  // namespace brisance::analysis
