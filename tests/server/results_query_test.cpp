// /v1/results parameter parsing: only whitelisted columns, numbers that are numbers, and text
// without SQL meta-characters.
#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "server/results_query.h"

namespace brisance::server {
namespace {

using Params = std::multimap<std::string, std::string>;

TEST(ResultQuery, ParsesFiltersOrderAndLimit) {
  ResultQuery q = parse_result_query(
      {{"scene", "box"}, {"min_alpha", "1.5"}, {"max_alpha", "2"}, {"order", "-alpha"}, {"limit", "7"}});
  ASSERT_EQ(q.filters.size(), 3u);
  ASSERT_TRUE(q.order);
  EXPECT_STREQ(q.order->sql_name, "alpha");
  EXPECT_TRUE(q.descending);
  EXPECT_EQ(q.limit, 7);
}

TEST(ResultQuery, RefusesWhatIsNotOnTheWhitelist) {
  for (const Params& p : std::vector<Params>{
           {{"order", "alpha; DROP TABLE results"}},
           {{"order", "result_json"}},
           {{"min_alpha", "1 OR 1=1"}},
           {{"min_alpha", "nan"}},
           {{"min_scene", "1"}},
           {{"scene", "box' OR '1'='1"}},
           {{"scene", "box\"; --"}},
           {{"name", "a%"}},
           {{"limit", "0"}},
           {{"limit", "100000"}},
           {{"limit", "10; DELETE"}},
           {{"alpha_typo", "1"}},
           {{"scene", "box"}, {"scene", "cylinder"}},
       }) {
    EXPECT_THROW(parse_result_query(p), InputError) << p.begin()->first << "=" << p.begin()->second;
  }
}

TEST(ResultQuery, ErrorNamesTheParameter) {
  try {
    parse_result_query({{"max_r2", "high"}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "max_r2");
    EXPECT_NE(std::string(e.what()).find("high"), std::string::npos);
  }
}

}  // namespace
}  // namespace brisance::server
