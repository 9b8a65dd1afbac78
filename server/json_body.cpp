#include "server/json_body.h"

#include <set>
#include <vector>

#include "server/api_error.h"

namespace brisance::server {

namespace {

using nlohmann::json;

struct Refusal {
  std::string message;
};

// nlohmann's messages quote the offending input verbatim ("last read: '...'"), which may be
// invalid UTF-8 or very long; only the part before that is kept.
std::string reason_of(const json::parse_error& e) {
  std::string what = e.what();
  auto colon = what.find("syntax error");
  if (colon != std::string::npos) what = what.substr(colon);
  auto last = what.find("; last read");
  if (last != std::string::npos) what = what.substr(0, last);
  return what;
}

}  // namespace

json parse_json_body(const std::string& body, int max_depth) {
  // One set of keys per object being read; the parser reports events in document order.
  std::vector<std::set<std::string>> keys;
  auto check = [&](int depth, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        if (depth >= max_depth)
          throw Refusal{"the document is nested deeper than " + std::to_string(max_depth) +
                        " levels"};
        if (event == json::parse_event_t::object_start) keys.emplace_back();
        break;
      case json::parse_event_t::object_end:
        if (!keys.empty()) keys.pop_back();
        break;
      case json::parse_event_t::key: {
        const std::string& k = parsed.get_ref<const std::string&>();
        if (!keys.empty() && !keys.back().insert(k).second)
          throw Refusal{"the key " + dump_json(json(k)).substr(0, 80) +
                        " appears twice in one object"};
        break;
      }
      default: break;
    }
    return true;
  };
  try {
    return json::parse(body, check);
  } catch (const Refusal& r) {
    throw ApiError(400, "malformed_json", "the body is not acceptable JSON: " + r.message);
  } catch (const json::parse_error& e) {
    throw ApiError(400, "malformed_json",
                   "the body is not valid JSON (at byte " + std::to_string(e.byte) + "): " +
                       reason_of(e));
  } catch (const json::out_of_range& e) {
    // "number overflow parsing '1e400'": the only out_of_range the parser raises.
    std::string what = e.what(), token;
    auto a = what.find('\''), b = what.rfind('\'');
    if (a != std::string::npos && b > a) token = what.substr(a + 1, std::min<std::size_t>(b - a - 1, 40));
    throw ApiError(400, "malformed_json",
                   "the body holds the number " + token +
                       ", outside the range of a double (about ±1.8e308)");
  } catch (const json::exception& e) {
    throw ApiError(400, "malformed_json", "the body is not valid JSON");
  }
}

std::string dump_json(const json& doc) {
  return doc.dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace brisance::server
