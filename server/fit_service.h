#pragma once
// POST /v1/fits: a sieving table (text/csv: mesh_mm,mpf_percent) or an n(s) table
// (application/json: {"n_s": [[s, n], ...]}) fitted now, without a simulation. The request's
// options and size are checked here; the fit itself runs in a FitRunner child with a time and
// a memory limit.
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "server/engine_hooks.h"
#include "server/fit_runner.h"

namespace brisance::server {

class FitService {
 public:
  FitService(EngineHooks engine, FitRunner& runner) : engine_(std::move(engine)), runner_(runner) {}

  /// `content_type` picks the input kind unless the `kind` parameter does; options come from
  /// the query parameters (kind, fine, inter, regions, table_e, drop_row (repeatable),
  /// x_min_mm, fit), parsed by analysis::set_fit_option like `brisance fit`'s options.
  /// Throws ApiError (400 bad input or too many rows, 415 unsupported type, 422/503 from the
  /// runner).
  nlohmann::json fit(const std::string& body, const std::string& content_type,
                     const std::multimap<std::string, std::string>& params);

 private:
  EngineHooks engine_;
  FitRunner& runner_;
};

}  // namespace brisance::server
