// The job page's content for each state: the plot scales without clipping, a running job
// shows its phase before the first step, a failure says what to do.
#include <regex>

#include "server/views.h"
#include "server_test_support.h"

namespace brisance::server {
namespace {

using nlohmann::json;

JobStatus status_in(JobState state, const std::optional<std::string>& error = std::nullopt) {
  JobStatus st;
  st.job.id = 7;
  st.job.name = "page";
  st.job.state = state;
  st.job.error = error;
  st.job.created_at_s = 1.7e9;
  return st;
}

TEST(ServiceViews, TheEmbeddedPlotGetsAViewBoxSoItScales) {
  json result = testing::fake_run(testing::small_job(1), RunControl{});
  const std::string svg = testing::fake_engine().plot_svg(result);
  const std::string page = job_page_html(status_in(JobState::succeeded), result, svg);
  std::smatch m;
  const std::string embedded = page.substr(page.find("<svg"));
  ASSERT_TRUE(std::regex_search(embedded, m, std::regex(R"re(<svg[^>]*viewBox="0 0 ([0-9.]+) ([0-9.]+)")re")))
      << embedded.substr(0, 300);
  std::smatch w;
  ASSERT_TRUE(std::regex_search(embedded, w, std::regex(R"re(<svg[^>]* width=["']([0-9.]+)["'])re")));
  EXPECT_EQ(m[1].str(), w[1].str());
}

TEST(ServiceViews, ARunningJobBeforeItsFirstStepShowsThePreparationPhase) {
  const std::string page = job_page_html(status_in(JobState::running), nullptr, std::nullopt);
  EXPECT_NE(page.find("building the scene"), std::string::npos);
  JobStatus stepping = status_in(JobState::running);
  stepping.job.simulated_us = 0.5;
  EXPECT_EQ(job_page_html(stepping, nullptr, std::nullopt).find("building the scene"), std::string::npos);
}

TEST(ServiceViews, FailuresSayWhatToDo) {
  for (const auto& [reason, advice] : std::vector<std::pair<std::string, std::string>>{
           {"instability: energy balance error 3 exceeds run.max_energy_error = 0.1", "run.dt_safety"},
           {"instability: non-finite position or velocity at step 12", "run.dt_safety"},
           {"the service died while this job was running, 3 times (limit 3); not retried", "service log"},
           {"internal error: vector::_M_range_check", "report it"},
           {"invalid job at /scene/size_mm: too small", "named field"}}) {
    const std::string page = job_page_html(status_in(JobState::failed, reason), nullptr, std::nullopt);
    EXPECT_NE(page.find("what to do"), std::string::npos) << reason;
    EXPECT_NE(page.find(advice), std::string::npos) << reason;
  }
}

}  // namespace
}  // namespace brisance::server
