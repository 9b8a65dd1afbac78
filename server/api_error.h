#pragma once
// An error the API answers with a status and a JSON body {error, pointer, message}.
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

 private:
  int status_;
  std::string code_;
  std::string pointer_;
};

}  // namespace brisance::server
