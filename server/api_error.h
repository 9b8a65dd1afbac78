#pragma once
// An error the API answers with a status and a JSON body {error, pointer, message}; a 503 may
// say when to retry (Retry-After).
#include <optional>
#include <stdexcept>
#include <string>

namespace brisance::server {

class ApiError : public std::runtime_error {
 public:
  ApiError(int status, std::string code, const std::string& message, std::string pointer = "")
      : std::runtime_error(message), status_(status), code_(std::move(code)),
        pointer_(std::move(pointer)) {}
  int status() const { return status_; }
  const std::string& code() const { return code_; }
  const std::string& pointer() const { return pointer_; }
  std::optional<int> retry_after_s() const { return retry_after_s_; }
  void set_retry_after_s(int s) { retry_after_s_ = s; }

 private:
  int status_;
  std::string code_;
  std::string pointer_;
  std::optional<int> retry_after_s_;
};

}  // namespace brisance::server
