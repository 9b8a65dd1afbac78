#include "server/views.h"

#include <cstdio>
#include <sstream>

namespace brisance::server {

namespace {
nlohmann::json opt(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}
nlohmann::json opt_time(const std::optional<double>& t) {
  return t ? nlohmann::json(iso8601_utc(*t)) : nlohmann::json(nullptr);
}
std::string fmt(double x, const char* f = "%.3g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}
/// The plot's own width and height become its viewBox, so the page's CSS can scale it to the
/// column without cutting off the right-hand (MPF) panel.
std::string scalable_svg(const std::string& svg) {
  const auto open = svg.find("<svg");
  if (open == std::string::npos) return svg;
  const auto close = svg.find('>', open);
  if (close == std::string::npos) return svg;
  const std::string tag = svg.substr(open, close - open);
  if (tag.find("viewBox") != std::string::npos) return svg.substr(open);
  auto attribute = [&](const char* name) -> std::optional<double> {
    for (const char* quote : {"\"", "'"}) {
      const std::string key = std::string(" ") + name + "=" + quote;
      auto at = tag.find(key);
      if (at == std::string::npos) continue;
      try {
        return std::stod(tag.substr(at + key.size()));
      } catch (const std::exception&) {
        return std::nullopt;
      }
    }
    return std::nullopt;
  };
  // Inline in HTML the XML prolog before <svg has no meaning; the element alone is embedded.
  std::string out = svg.substr(open);
  auto w = attribute("width"), h = attribute("height");
  if (!w || !h || !(*w > 0) || !(*h > 0)) return out;
  out.insert(4, " viewBox=\"0 0 " + fmt(*w, "%g") + " " + fmt(*h, "%g") + "\"");
  return out;
}

}  // namespace

std::string failure_hint(const std::string& error) {
  auto has = [&](const char* s) { return error.find(s) != std::string::npos; };
  if (has("non-finite") || has("energy balance error"))
    return "The run became unstable. Lower run.dt_safety (e.g. to 0.3), or check that the load "
           "magnitudes (load.P_peak_MPa, load.strain_rate_per_s) are physical; if the load "
           "injects energy faster than it is booked, raise run.max_energy_error.";
  if (has("GiB") || has("memory") || has("max_particles"))
    return "The scene is too large for this machine. Use a larger scene.particle_diameter_mm or "
           "a smaller scene, or raise limits.memory_fraction.";
  if (has("the service died while this job was running"))
    return "The service stopped during this job several times (a crash, the out-of-memory "
           "killer, or restarts). Check the service log; if it ran out of memory, use a larger "
           "scene.particle_diameter_mm or a smaller scene.";
  if (has("cancelled")) return "Submit the job again to run it.";
  if (has("invalid job at")) return "Fix the named field and submit the job again.";
  if (has("internal error"))
    return "This is a fault in brisance, not in the job: report it with this page's status JSON "
           "and the service log.";
  return "";
}

std::string job_path(std::int64_t id) { return "/v1/jobs/" + std::to_string(id); }

nlohmann::json job_links(std::int64_t id) {
  std::string p = job_path(id);
  return {{"self", p},          {"result", p + "/result"},   {"fsd_csv", p + "/fsd.csv"},
          {"mpf_csv", p + "/mpf.csv"}, {"plot_svg", p + "/plot.svg"}, {"page", p + "/page"}};
}

nlohmann::json job_ack_json(const JobRecord& j) {
  return {{"id", j.id}, {"state", to_string(j.state)}, {"links", job_links(j.id)}};
}

nlohmann::json job_json(const JobStatus& st) {
  const JobRecord& j = st.job;
  double now = now_unix_s();
  double progress = j.progress, simulated_us = j.simulated_us;
  std::optional<double> eta_s = j.eta_s, psps = j.particle_steps_per_s;
  if (st.live) {
    progress = st.live->progress;
    simulated_us = st.live->simulated_us;
    eta_s = st.live->eta_s;
    psps = st.live->particle_steps_per_s;
  }
  nlohmann::json timings = {
      {"queued_s", (j.started_at_s.value_or(j.state == JobState::queued ? now : j.created_at_s)) -
                       j.created_at_s},
      {"run_s", j.run_s ? nlohmann::json(*j.run_s)
                        : (j.state == JobState::running && j.started_at_s
                               ? nlohmann::json(now - *j.started_at_s)
                               : nlohmann::json(nullptr))}};
  nlohmann::json out = {{"id", j.id},
                        {"name", j.name},
                        {"scene", j.scene_kind},
                        {"state", to_string(j.state)},
                        {"progress", progress},
                        {"simulated_us", simulated_us},
                        {"t_end_us", opt(j.t_end_us)},
                        {"eta_s", j.state == JobState::running ? opt(eta_s) : nlohmann::json(nullptr)},
                        {"particle_steps_per_s", opt(psps)},
                        {"attempts", j.attempts},
                        {"cancel_requested", j.cancel_requested},
                        {"error", j.error ? nlohmann::json(*j.error) : nlohmann::json(nullptr)},
                        {"spec_hash", j.spec_hash},
                        {"created_at", iso8601_utc(j.created_at_s)},
                        {"started_at", opt_time(j.started_at_s)},
                        {"finished_at", opt_time(j.finished_at_s)},
                        {"timings", timings},
                        {"links", job_links(j.id)}};
  if (j.idempotency_key) out["idempotency_key"] = *j.idempotency_key;
  if (j.executor) out["executor"] = *j.executor;
  if (j.executor_ref) out["executor_ref"] = *j.executor_ref;
  return out;
}

std::string html_escape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string job_page_html(const JobStatus& st, const nlohmann::json& result,
                          const std::optional<std::string>& plot_svg) {
  nlohmann::json j = job_json(st);
  const JobRecord& r = st.job;
  std::string p = job_path(r.id);
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n";
  if (!is_final(r.state)) h << "<meta http-equiv=\"refresh\" content=\"2\">\n";
  h << "<title>brisance job " << r.id << " — " << html_escape(r.name) << "</title>\n"
    << "<style>body{font-family:sans-serif;margin:2em;max-width:60em}"
       "table{border-collapse:collapse}td,th{padding:.2em .8em;text-align:left;"
       "border-bottom:1px solid #ddd}progress{width:20em}.state{font-weight:bold}"
       ".failed,.cancelled{color:#a00}.succeeded{color:#070}"
       "#plot svg{max-width:100%;height:auto}</style></head><body>\n";
  h << "<h1>Job " << r.id << ": " << html_escape(r.name) << "</h1>\n";
  h << "<p>State: <span id=\"state\" class=\"state " << to_string(r.state) << "\">"
    << to_string(r.state) << "</span></p>\n";
  double progress = j["progress"].get<double>();
  h << "<p><progress id=\"progress\" max=\"1\" value=\"" << fmt(progress, "%.4f") << "\"></progress> "
    << fmt(100 * progress, "%.1f") << " %</p>\n<table>\n";
  auto row = [&](const char* k, const std::string& v) {
    h << "<tr><th>" << k << "</th><td>" << html_escape(v) << "</td></tr>\n";
  };
  row("scene", r.scene_kind);
  row("simulated", fmt(j["simulated_us"].get<double>()) + " µs" +
                       (r.t_end_us ? " of " + fmt(*r.t_end_us) + " µs" : std::string()));
  if (!j["eta_s"].is_null()) row("ETA", fmt(j["eta_s"].get<double>()) + " s");
  if (!j["particle_steps_per_s"].is_null())
    row("speed", fmt(j["particle_steps_per_s"].get<double>()) + " particle-steps/s");
  row("attempts", std::to_string(r.attempts));
  row("created", j["created_at"].get<std::string>());
  if (r.run_s) row("run time", fmt(*r.run_s) + " s");
  if (r.state == JobState::running && j["simulated_us"].get<double>() == 0)
    row("phase", "preparing: building the scene and finding the stable time step (minutes on "
                 "scenes of millions of particles)");
  if (r.error) {
    row("reason", *r.error);
    if (std::string hint = failure_hint(*r.error); !hint.empty()) row("what to do", hint);
  }
  if (result.is_object() && result.contains("fragments") && result["fragments"].is_object()) {
    const auto& f = result["fragments"];
    if (f.contains("count") && f["count"].is_number()) row("fragments", f["count"].dump());
    if (f.contains("largest_mass_fraction") && f["largest_mass_fraction"].is_number())
      row("largest fragment", fmt(f["largest_mass_fraction"].get<double>()) + " of the mass");
  }
  if (result.is_object() && result.contains("fit") && result["fit"].is_object()) {
    const auto& fit = result["fit"];
    if (fit.contains("selected") && fit["selected"].is_string())
      row("fit", fit["selected"].get<std::string>());
    for (const char* k : {"alpha", "beta", "s_f", "s_i", "s_b", "r2"}) {
      if (!fit.contains(k) || !fit[k].is_number()) continue;
      std::string v = fmt(fit[k].get<double>(), "%.4g");
      std::string e = std::string(k) + "_err";
      if (fit.contains(e) && fit[e].is_number()) v += " ± " + fmt(fit[e].get<double>(), "%.2g");
      row(k, v);
    }
  }
  h << "</table>\n";
  if (plot_svg) {
    h << "<h2>n(s) and MPF</h2>\n<div id=\"plot\">" << scalable_svg(*plot_svg) << "</div>\n";
  }
  h << "<p><a href=\"" << p << "\">status JSON</a>";
  if (r.state == JobState::succeeded)
    h << " · <a href=\"" << p << "/result\">result JSON</a> · <a href=\"" << p
      << "/fsd.csv\">n(s) CSV</a> · <a href=\"" << p << "/mpf.csv\">MPF CSV</a> · <a href=\"" << p
      << "/plot.svg\">plot SVG</a>";
  h << "</p>\n</body></html>\n";
  return h.str();
}

}  // namespace brisance::server
