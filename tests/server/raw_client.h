#pragma once
// A deliberately low-level HTTP client for the hostile-client tests: raw loopback TCP, so a test
// can send half a request, trickle headers, lie about lengths or never read the answer. Every
// operation has a deadline, so a server that stalls fails the test instead of hanging it.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>

namespace brisance::server::testing {

struct RawResponse {
  int status = 0;
  std::string head;  ///< status line and headers
  std::string body;
  std::string header(std::string_view name) const {
    std::istringstream in(head);
    std::string line;
    while (std::getline(in, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      auto colon = line.find(':');
      if (colon == std::string::npos || colon != name.size()) continue;
      bool same = true;
      for (std::size_t i = 0; i < colon; ++i)
        same &= std::tolower(static_cast<unsigned char>(line[i])) ==
                std::tolower(static_cast<unsigned char>(name[i]));
      if (same) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
    return {};
  }
};

class RawClient {
 public:
  explicit RawClient(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      ::close(fd_);
      fd_ = -1;
    }
    int one = 1;
    if (fd_ >= 0) ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  }
  ~RawClient() {
    if (fd_ >= 0) ::close(fd_);
  }
  RawClient(const RawClient&) = delete;
  RawClient& operator=(const RawClient&) = delete;

  bool connected() const { return fd_ >= 0; }
  int fd() const { return fd_; }

  /// Sends all of `data` within `timeout_s`; false when the peer closed or reset, or on timeout.
  bool send(std::string_view data, double timeout_s = 5) {
    const auto end = deadline(timeout_s);
    while (!data.empty()) {
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, ms_left(end)) <= 0) return false;
      ssize_t n = ::send(fd_, data.data(), data.size(), MSG_NOSIGNAL);
      if (n <= 0) return false;
      data.remove_prefix(static_cast<std::size_t>(n));
    }
    return true;
  }

  /// True when the server has sent something that is waiting to be read.
  bool readable() const {
    pollfd p{fd_, POLLIN, 0};
    return ::poll(&p, 1, 0) > 0 && (p.revents & POLLIN);
  }

  /// One response: the status line, headers and a Content-Length body (1xx answers count as
  /// responses; `with_body` false for the answer to HEAD). nullopt when none arrives in time or
  /// the connection ends first.
  std::optional<RawResponse> read_response(double timeout_s, bool with_body = true) {
    const auto end = deadline(timeout_s);
    for (;;) {
      auto head_end = pending_.find("\r\n\r\n");
      if (head_end != std::string::npos) {
        RawResponse r;
        r.head = pending_.substr(0, head_end + 2);
        if (r.head.rfind("HTTP/1.", 0) != 0 || r.head.size() < 12) return std::nullopt;
        r.status = std::atoi(r.head.c_str() + 9);
        std::size_t length = 0;
        if (auto cl = r.header("Content-Length"); !cl.empty() && with_body) length = std::stoul(cl);
        while (pending_.size() < head_end + 4 + length)
          if (!fill(end)) return std::nullopt;
        r.body = pending_.substr(head_end + 4, length);
        pending_.erase(0, head_end + 4 + length);
        return r;
      }
      if (!fill(end)) return std::nullopt;
    }
  }

  /// True when the server closes the connection (EOF or reset) within `timeout_s`; what it
  /// sends before is read and discarded.
  bool wait_closed(double timeout_s) {
    const auto end = deadline(timeout_s);
    char buf[4096];
    for (;;) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, ms_left(end)) <= 0) return false;
      ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) return true;
    }
  }

 private:
  using Clock = std::chrono::steady_clock;
  static Clock::time_point deadline(double s) {
    return Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  }
  static int ms_left(Clock::time_point end) {
    auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now()).count();
    return ms > 0 ? static_cast<int>(ms) : 0;
  }
  bool fill(Clock::time_point end) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, ms_left(end)) <= 0) return false;
    char buf[65536];
    ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    if (n <= 0) return false;
    pending_.append(buf, static_cast<std::size_t>(n));
    return true;
  }

  int fd_ = -1;
  std::string pending_;
};

/// A complete request with Connection: close.
inline std::string raw_request(const std::string& method, const std::string& target,
                               const std::string& extra_headers = "", const std::string& body = "") {
  std::string r = method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n" + extra_headers;
  const bool framed = extra_headers.find("Content-Length:") != std::string::npos ||
                      extra_headers.find("Transfer-Encoding:") != std::string::npos;
  if (!framed && (!body.empty() || method == "POST"))
    r += "Content-Length: " + std::to_string(body.size()) + "\r\n";
  return r + "\r\n" + body;
}

/// Peak resident set of a process (VmHWM), in bytes; 0 when unknown.
inline std::size_t peak_rss_bytes(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stoul(line.substr(6)) * 1024;
  return 0;
}

}  // namespace brisance::server::testing
