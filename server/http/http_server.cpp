#include "server/http/http_server.h"

#include <array>
#include <chrono>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <unordered_map>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/asio/thread_pool.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/http/error.hpp>
#include <boost/beast/http/parser.hpp>
#include <boost/beast/http/read.hpp>
#include <boost/beast/http/string_body.hpp>
#include <boost/beast/http/write.hpp>

namespace brisance::server {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;

namespace {

std::chrono::steady_clock::duration seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(s));
}

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

// After an early refusal the client may still be sending; reading (and discarding) for a moment
// before closing lets it see the answer instead of a connection reset. A close with the client's
// bytes unread resets the connection, and a client still writing then sees a write error, not the
// 413: so the byte cap must exceed any body a client plausibly sends without Expect (curl sends
// up to 1 MB without asking, scripts 10 MB and more). The time cap bounds what a hostile client
// costs: one 16 KB read after another for at most a second.
constexpr double kDrainSeconds = 1.0;
constexpr std::size_t kDrainBytes = 64 << 20;
constexpr std::size_t kReadChunk = 16 << 10;
// Connections beyond --max-connections that may still ask GET /healthz (anything else gets a
// 503), so a crowd of slow clients never blinds the liveness probe; beyond these, closed at once.
constexpr int kOverflowConnections = 32;
constexpr double kOverflowHeaderSeconds = 2;

enum class SessionKind { counted, overflow };

class Session;

}  // namespace

struct HttpServer::Impl {
  HttpLimits limits;
  Handler handler;
  ErrorResponder error;
  ResponseObserver observe;
  HttpTransportStats stats;
  std::atomic<bool> stopping{false};
  std::atomic<int> pending{0};  // requests handed to the pool, not yet answered by it
  std::atomic<int> overflow_open{0};
  bool loopback = false;
  bool started = false;
  bool stopped = false;

  std::mutex sessions_mutex;
  std::unordered_map<Session*, std::weak_ptr<Session>> sessions;

  // Destroyed before the members above: pending operations own sessions, whose destructors
  // reach back into the registry and the counters.
  asio::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  std::optional<asio::steady_timer> accept_retry;
  std::unique_ptr<asio::thread_pool> pool;
  std::thread io_thread;

  void do_accept();
  void close_all();
};

namespace {

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(HttpServer::Impl& srv, tcp::socket socket, SessionKind kind)
      : srv_(srv), stream_(std::move(socket)), deadline_(stream_.get_executor()),
        buffer_(srv.limits.max_header_bytes + kReadChunk), kind_(kind) {
    beast::error_code ec;
    auto ep = stream_.remote_endpoint(ec);
    if (!ec) remote_ = ep.address().to_string();
    stream_.set_option(tcp::no_delay(true), ec);
  }
  ~Session() {
    {
      std::lock_guard lock(srv_.sessions_mutex);
      srv_.sessions.erase(this);
    }
    if (kind_ == SessionKind::counted) srv_.stats.open_connections--;
    else srv_.overflow_open--;
  }

  /// A counted connection reads requests under the full limits; an overflow connection (over
  /// --max-connections) gets a short header deadline, no body, and only GET /healthz.
  void start() {
    {
      std::lock_guard lock(srv_.sessions_mutex);
      srv_.sessions.emplace(this, weak_from_this());
    }
    read_header(kind_ == SessionKind::counted
                    ? srv_.limits.header_timeout_s
                    : std::min(srv_.limits.header_timeout_s, kOverflowHeaderSeconds));
  }

  /// Runs on the session's strand (posted by HttpServer::stop).
  void on_stop() {
    if (!busy_) close();
  }

  void close() {
    beast::error_code ec;
    deadline_.cancel();
    stream_.shutdown(tcp::socket::shutdown_both, ec);
    stream_.close(ec);
  }

 private:
  // The deadline of the operation in flight. On expiry the socket's operations are cancelled
  // (not the socket closed), so a timed-out request can still be answered 408.
  void expires_after(double s) {
    timed_out_ = false;
    const unsigned generation = ++deadline_generation_;
    deadline_.expires_after(seconds(s));
    deadline_.async_wait([weak = weak_from_this(), generation](beast::error_code ec) {
      if (ec) return;
      auto self = weak.lock();
      // An expiry already queued when its operation finished must not hit the next one.
      if (self && generation == self->deadline_generation_) {
        self->timed_out_ = true;
        beast::error_code ignored;
        self->stream_.cancel(ignored);
      }
    });
  }
  /// The operation finished: its deadline no longer applies. Returns the error to act on,
  /// with a cancellation by the deadline reported as beast::error::timeout.
  beast::error_code settle(beast::error_code ec) {
    ++deadline_generation_;
    deadline_.cancel();
    if (timed_out_ && ec == asio::error::operation_aborted) return beast::error::timeout;
    return ec;
  }

  void wait_for_next_request() {
    if (srv_.stopping) return close();
    if (buffer_.size() > 0) return read_header(srv_.limits.header_timeout_s);  // pipelined
    // Idle keep-alive: wait for the first byte of the next request with the idle timeout, then
    // give the rest of its header the header timeout.
    expires_after(srv_.limits.idle_timeout_s);
    stream_.async_read_some(buffer_.prepare(kReadChunk),
                            [self = shared_from_this()](beast::error_code ec, std::size_t n) {
                              ec = self->settle(ec);
                              if (ec) return self->close();
                              self->buffer_.commit(n);
                              self->read_header(self->srv_.limits.header_timeout_s);
                            });
  }

  void read_header(double timeout_s) {
    if (srv_.stopping) return close();
    parser_.emplace();
    parser_->header_limit(static_cast<std::uint32_t>(srv_.limits.max_header_bytes));
    parser_->body_limit(kind_ == SessionKind::counted ? srv_.limits.max_body_bytes : 0);
    expires_after(timeout_s);
    http::async_read_header(stream_, buffer_, *parser_,
                            [self = shared_from_this()](beast::error_code ec, std::size_t) {
                              self->on_header(self->settle(ec));
                            });
  }

  void on_header(beast::error_code ec) {
    if (ec) return on_read_error(ec, "the request line and headers",
                                 srv_.limits.header_timeout_s, "--header-timeout");
    auto& req = parser_->get();
    if (kind_ == SessionKind::overflow) {
      const auto target = req.target();
      const bool probe = (req.method() == http::verb::get || req.method() == http::verb::head) &&
                         target.substr(0, target.find('?')) == "/healthz";
      if (!probe) {
        srv_.stats.connections_refused++;
        HttpResponse r = srv_.error(503, "too_many_connections",
                                    "the service has " + std::to_string(srv_.limits.max_connections) +
                                        " open connections (--max-connections); retry shortly");
        r.set_header("Retry-After", "1");
        return refuse(std::move(r));
      }
    }
    if (req.count(http::field::transfer_encoding) && !parser_->chunked())
      return refuse_request(501, "not_implemented",
                            "Transfer-Encoding '" + std::string(req[http::field::transfer_encoding]) +
                                "' is not supported; send Content-Length or chunked");
    auto expect = req[http::field::expect];
    bool continue_first = false;
    if (!expect.empty()) {
      if (!beast::iequals(expect, "100-continue"))
        return refuse_request(417, "expectation_failed",
                              "Expect: " + std::string(expect) + " is not supported");
      continue_first = !parser_->is_done();
    }
    if (parser_->is_done()) return dispatch();
    if (continue_first) {
      static const std::string kContinue = "HTTP/1.1 100 Continue\r\n\r\n";
      expires_after(srv_.limits.write_timeout_s);
      asio::async_write(stream_, asio::buffer(kContinue),
                        [self = shared_from_this()](beast::error_code ec, std::size_t) {
                          if (self->settle(ec)) return self->close();
                          self->read_body();
                        });
      return;
    }
    read_body();
  }

  void read_body() {
    expires_after(srv_.limits.body_timeout_s);
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) {
                       ec = self->settle(ec);
                       if (ec) return self->on_read_error(ec, "the body", self->srv_.limits.body_timeout_s,
                                                          "--body-timeout");
                       self->dispatch();
                     });
  }

  void on_read_error(beast::error_code ec, const std::string& what, double timeout_s,
                     const char* flag) {
    if (ec == beast::error::timeout) {
      (what == "the body" ? srv_.stats.body_timeouts : srv_.stats.header_timeouts)++;
      return refuse_request(408, "request_timeout",
                            what + " took longer than " + seconds_text(timeout_s) + " s (" + flag +
                                ")");
    }
    if (ec == http::error::body_limit) {
      srv_.stats.bodies_too_large++;
      return refuse_request(413, "payload_too_large",
                            "the body is larger than this service's limit of " +
                                std::to_string(srv_.limits.max_body_bytes) + " bytes (--max-body)");
    }
    if (ec == http::error::header_limit || ec == http::error::buffer_overflow) {
      srv_.stats.malformed_requests++;
      return refuse_request(431, "headers_too_large",
                            "the request line and headers are larger than " +
                                std::to_string(srv_.limits.max_header_bytes) + " bytes");
    }
    if (ec == http::error::end_of_stream || ec == asio::error::eof ||
        ec == asio::error::connection_reset || ec == asio::error::operation_aborted ||
        ec == http::error::partial_message || srv_.stopping)
      return close();
    srv_.stats.malformed_requests++;
    refuse_request(400, "bad_request", "malformed HTTP request: " + ec.message());
  }

  void dispatch() {
    auto msg = parser_->release();
    parser_.reset();
    HttpRequest r;
    r.method = std::string(msg.method_string());
    r.target = std::string(msg.target());
    const auto q = r.target.find('?');
    r.path = r.target.substr(0, q);
    if (q != std::string::npos) r.query = r.target.substr(q + 1);
    for (const auto& f : msg) r.headers.emplace_back(std::string(f.name_string()), std::string(f.value()));
    r.body = std::move(msg.body());
    r.remote = remote_;
    version_ = msg.version();
    keep_alive_ = kind_ == SessionKind::counted && msg.keep_alive() &&
                  ++served_ < srv_.limits.max_requests_per_connection;
    const bool head = r.method == "HEAD";

    if (srv_.pending.fetch_add(1) >= srv_.limits.max_pending_requests) {
      srv_.pending--;
      srv_.stats.busy_refusals++;
      HttpResponse busy = srv_.error(503, "busy",
                                     "every HTTP handler is busy and " +
                                         std::to_string(srv_.limits.max_pending_requests) +
                                         " requests are waiting; retry shortly");
      busy.set_header("Retry-After", "1");
      return write(std::move(busy), head);
    }
    busy_ = true;
    asio::post(*srv_.pool, [self = shared_from_this(), r = std::move(r), head]() mutable {
      HttpResponse out;
      try {
        self->srv_.handler(r, out);
      } catch (const std::exception& e) {
        out = self->srv_.error(500, "internal", e.what());
      } catch (...) {
        out = self->srv_.error(500, "internal", "unknown error");
      }
      self->srv_.pending--;
      auto ex = self->stream_.get_executor();
      asio::post(ex, [self = std::move(self), out = std::move(out), head]() mutable {
        self->write(std::move(out), head);
      });
    });
  }

  void fill(const HttpResponse& out, bool head, bool keep_alive) {
    res_ = {};
    res_.version(version_);
    res_.result(static_cast<unsigned>(out.status));
    res_.set(http::field::server, "brisance");
    for (const auto& [k, v] : out.headers) res_.insert(k, v);
    if (!out.content_type.empty()) res_.set(http::field::content_type, out.content_type);
    res_.keep_alive(keep_alive);
    if (head) {
      res_.content_length(out.body.size());
    } else {
      res_.body() = out.body;
      res_.prepare_payload();
    }
  }

  void write(HttpResponse out, bool head) {
    busy_ = true;
    const bool keep = keep_alive_ && !srv_.stopping;
    fill(out, head, keep);
    if (srv_.observe) srv_.observe(out.status);
    expires_after(srv_.limits.write_timeout_s);
    http::async_write(stream_, res_, [self = shared_from_this(), keep](beast::error_code ec, std::size_t) {
      self->busy_ = false;
      if (self->settle(ec)) return self->close();
      if (!keep) return self->close_gracefully();
      self->wait_for_next_request();
    });
  }

  /// An answer before the request was read in full: the connection closes after it.
  void refuse_request(int status, const std::string& code, const std::string& message) {
    refuse(srv_.error(status, code, message));
  }

  void refuse(HttpResponse r) {
    parser_.reset();
    keep_alive_ = false;
    fill(r, false, false);
    if (srv_.observe) srv_.observe(r.status);
    busy_ = true;
    expires_after(std::min(srv_.limits.write_timeout_s, 2.0));
    http::async_write(stream_, res_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->busy_ = false;
      if (self->settle(ec)) return self->close();
      self->close_gracefully();
    });
  }

  void close_gracefully() {
    beast::error_code ec;
    stream_.shutdown(tcp::socket::shutdown_send, ec);
    if (ec || srv_.stopping) return close();
    drained_ = 0;
    drain_ = std::make_unique<std::array<char, kReadChunk>>();
    expires_after(kDrainSeconds);
    drain_more();
  }

  void drain_more() {
    stream_.async_read_some(asio::buffer(*drain_),
                            [self = shared_from_this()](beast::error_code ec, std::size_t n) {
                              ec = self->settle(ec);
                              self->drained_ += n;
                              if (ec || self->drained_ > kDrainBytes || self->srv_.stopping)
                                return self->close();
                              self->drain_more();
                            });
  }

  HttpServer::Impl& srv_;
  tcp::socket stream_;
  asio::steady_timer deadline_;
  bool timed_out_ = false;
  unsigned deadline_generation_ = 0;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  http::response<http::string_body> res_;
  std::unique_ptr<std::array<char, kReadChunk>> drain_;
  std::size_t drained_ = 0;
  std::string remote_;
  unsigned version_ = 11;
  int served_ = 0;
  bool keep_alive_ = false;
  bool busy_ = false;  // a handler or a write is in flight: stop() lets it finish
  SessionKind kind_;
};

}  // namespace

void HttpServer::Impl::do_accept() {
  acceptor.async_accept(asio::make_strand(ioc), [this](beast::error_code ec, tcp::socket socket) {
    if (!acceptor.is_open() || stopping) return;
    if (ec) {
      // Out of file descriptors and the like: back off instead of spinning.
      accept_retry.emplace(ioc, std::chrono::milliseconds(50));
      accept_retry->async_wait([this](beast::error_code) { do_accept(); });
      return;
    }
    stats.connections_accepted++;
    if (stats.open_connections.load() < limits.max_connections) {
      stats.open_connections++;
      std::make_shared<Session>(*this, std::move(socket), SessionKind::counted)->start();
    } else if (overflow_open.load() < kOverflowConnections) {
      overflow_open++;
      std::make_shared<Session>(*this, std::move(socket), SessionKind::overflow)->start();
    } else {
      stats.connections_refused++;
      beast::error_code ignored;
      socket.close(ignored);
    }
    do_accept();
  });
}

void HttpServer::Impl::close_all() {
  std::vector<std::shared_ptr<Session>> live;
  {
    std::lock_guard lock(sessions_mutex);
    for (auto& [p, w] : sessions)
      if (auto s = w.lock()) live.push_back(std::move(s));
  }
  for (auto& s : live) s->close();
}

HttpServer::HttpServer(HttpLimits limits, Handler handler, ErrorResponder error,
                       ResponseObserver observe)
    : impl_(std::make_shared<Impl>()) {
  impl_->limits = limits;
  impl_->handler = std::move(handler);
  impl_->error = std::move(error);
  impl_->observe = std::move(observe);
}

HttpServer::~HttpServer() { stop(0); }

int HttpServer::bind(const std::string& host, int port) {
  Impl& s = *impl_;
  beast::error_code ec;
  tcp::resolver resolver(s.ioc);
  auto results = resolver.resolve(host, std::to_string(port), tcp::resolver::passive, ec);
  if (ec || results.empty())
    throw std::runtime_error("cannot resolve --host " + host + ": " + ec.message());
  tcp::endpoint ep = results.begin()->endpoint();
  s.acceptor.open(ep.protocol(), ec);
  if (!ec) s.acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) s.acceptor.bind(ep, ec);
  if (!ec) s.acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec)
    throw std::runtime_error("cannot listen on " + host + ":" + std::to_string(port) + ": " +
                             ec.message());
  s.loopback = ep.address().is_loopback();
  return s.acceptor.local_endpoint().port();
}

bool HttpServer::bound_to_loopback() const { return impl_->loopback; }

void HttpServer::start() {
  Impl& s = *impl_;
  if (s.started) return;
  s.started = true;
  s.pool = std::make_unique<asio::thread_pool>(static_cast<std::size_t>(s.limits.handler_threads));
  s.do_accept();
  s.io_thread = std::thread([&s] { s.ioc.run(); });
}

void HttpServer::stop(double drain_s) {
  Impl& s = *impl_;
  if (!s.started || s.stopped) return;
  s.stopped = true;
  s.stopping = true;
  asio::post(s.ioc, [&s] {
    beast::error_code ec;
    s.acceptor.close(ec);
    if (s.accept_retry) s.accept_retry->cancel();
    std::vector<std::shared_ptr<Session>> live;
    {
      std::lock_guard lock(s.sessions_mutex);
      for (auto& [p, w] : s.sessions)
        if (auto session = w.lock()) live.push_back(std::move(session));
    }
    for (auto& session : live) session->on_stop();
  });
  // Requests in flight may finish and be answered; everything else is already closing.
  auto end = std::chrono::steady_clock::now() + seconds(drain_s);
  for (;;) {
    bool empty;
    {
      std::lock_guard lock(s.sessions_mutex);
      empty = s.sessions.empty();
    }
    if ((empty && s.pending == 0) || std::chrono::steady_clock::now() >= end) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  asio::post(s.ioc, [&s] { s.close_all(); });
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  s.ioc.stop();
  if (s.io_thread.joinable()) s.io_thread.join();
  s.pool->stop();
  s.pool->join();
}

const HttpTransportStats& HttpServer::stats() const { return impl_->stats; }
const HttpLimits& HttpServer::limits() const { return impl_->limits; }

}  // namespace brisance::server
