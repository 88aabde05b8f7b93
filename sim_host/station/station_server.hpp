// dp-station's HTTP side (cpp-httplib, Debian libcpp-httplib-dev): the page, the state as JSON,
// Server-Sent Events at the status rate, login and the operator's commands. Every refusal
// answers a JSON {"error": "..."} with its HTTP status and is counted:
//   400 malformed JSON or a bad field, 401 not logged in (or a wrong password), 403 a viewer
//   station (no operator key), 404 no such page, 409 not possible now (replay, no estimate),
//   413 a body over max_body_bytes, 429 too many logins or commands, 503 too many event streams.
// POSTs must be application/json (a cross-site form cannot send that without a CORS preflight,
// which this server never grants) and the session cookie is SameSite=Strict and HttpOnly.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "sim_host/station/operator_login.hpp"
#include "sim_host/station/station.hpp"

namespace httplib {
class Server;
}

namespace dp::station {

struct ServerConfig {
  std::string address{"127.0.0.1"};  ///< localhost only unless told otherwise
  int port{8080};
  std::chrono::milliseconds live_period{100};  ///< an event per status frame (dpfw: 10 Hz)
  std::chrono::milliseconds history_period{1000};
  std::size_t max_event_clients{8U};
  std::size_t max_body_bytes{4096U};
  int commands_per_second{2};  ///< per session, with a burst of command_burst
  int command_burst{5};
};

/// The replay's controls (only in a replay), shared with dp-station's loop under the lock.
struct ReplayControl {
  bool enabled{false};
  double speed{1.0};
  bool paused{false};
  TimeNs start_ns{0};
  TimeNs end_ns{0};
  TimeNs now_ns{0};
  TimeNs seek_ns{-1};  ///< requested by the page, taken by the loop
  std::string file;
};

struct ServerCounters {
  std::atomic<std::uint64_t> requests{0U};
  std::atomic<std::uint64_t> bad_request{0U};
  std::atomic<std::uint64_t> unauthorised{0U};
  std::atomic<std::uint64_t> forbidden{0U};
  std::atomic<std::uint64_t> not_found{0U};
  std::atomic<std::uint64_t> conflict{0U};
  std::atomic<std::uint64_t> too_large{0U};
  std::atomic<std::uint64_t> rate_limited{0U};
  std::atomic<std::uint64_t> event_clients_refused{0U};
  std::atomic<std::uint64_t> handler_exceptions{0U};
  std::atomic<std::uint64_t> logins{0U};
  std::atomic<std::uint64_t> login_failures{0U};
};

class StationServer {
 public:
  /// `station`, `lock`, `users` (may be null: nobody can log in) and `replay` outlive the
  /// server. `now` gives the station's bus time (called under the lock).
  StationServer(Station& station, std::mutex& lock, std::function<TimeNs()> now,
                const UserFile* users, ReplayControl* replay, ServerConfig cfg);
  ~StationServer();
  StationServer(const StationServer&) = delete;
  StationServer& operator=(const StationServer&) = delete;
  StationServer(StationServer&&) = delete;  // the routes capture `this`
  StationServer& operator=(StationServer&&) = delete;

  /// Binds the address; false with `why` set. The port actually bound is port() (0: any).
  [[nodiscard]] bool bind(std::string& why);
  [[nodiscard]] int port() const noexcept { return bound_port_; }
  /// Serves until stop() (blocking; run it in a thread).
  void serve();
  void stop();
  /// The loop has run a cycle: wakes the event streams. Thread-safe.
  void cycle_done();
  [[nodiscard]] const ServerCounters& counters() const noexcept { return counters_; }

 private:
  void routes();
  [[nodiscard]] std::string state_json(const std::string& user, bool with_history);

  Station& station_;
  std::mutex& lock_;
  std::function<TimeNs()> now_;
  const UserFile* users_;
  ReplayControl* replay_;
  ServerConfig cfg_;
  std::unique_ptr<httplib::Server> http_;
  int bound_port_{0};
  std::atomic<bool> stopping_{false};
  std::mutex event_mutex_;
  std::condition_variable event_cv_;
  std::uint64_t cycle_seq_{0U};
  std::size_t event_clients_{0U};
  std::mutex login_mutex_;
  LoginLimiter limiter_;
  SessionTable sessions_;
  struct Bucket {
    double tokens{0.0};
    std::chrono::steady_clock::time_point last{};
  };
  std::map<std::string, Bucket> command_buckets_;
  ServerCounters counters_;
};

}  // namespace dp::station
