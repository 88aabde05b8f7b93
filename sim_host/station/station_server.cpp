#include "sim_host/station/station_server.hpp"

#include <httplib.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "firmware/app/alarms.hpp"
#include "sim_host/station/web_assets.hpp"

namespace dp::station {
namespace {

using nlohmann::json;
using SteadyClock = std::chrono::steady_clock;

constexpr const char* kCookie = "dp_session";

void answer_error(httplib::Response& res, int status, const std::string& why) {
  res.status = status;
  res.set_content(json{{"error", why}}.dump(), "application/json");
}

std::string session_token(const httplib::Request& req) {
  const std::string cookies = req.get_header_value("Cookie");
  const std::string key = std::string(kCookie) + "=";
  std::size_t p = 0U;
  while (p < cookies.size()) {
    while (p < cookies.size() && (cookies[p] == ' ' || cookies[p] == ';')) {
      ++p;
    }
    const std::size_t end = std::min(cookies.find(';', p), cookies.size());
    if (cookies.compare(p, key.size(), key) == 0) {
      return cookies.substr(p + key.size(), end - p - key.size());
    }
    p = end;
  }
  return {};
}

bool json_body(const httplib::Request& req, httplib::Response& res, json& out) {
  const std::string type = req.get_header_value("Content-Type");
  if (type.rfind("application/json", 0) != 0U) {
    answer_error(res, 400, "a POST must be application/json");
    return false;
  }
  out = json::parse(req.body, nullptr, false);
  if (out.is_discarded() || !out.is_object()) {
    answer_error(res, 400, "the body is not a JSON object");
    return false;
  }
  return true;
}

// A finite number field, or an error naming it.
bool number_field(const json& j, const char* name, double& out, std::string& why) {
  const auto it = j.find(name);
  if (it == j.end() || !it->is_number()) {
    why = std::string("field '") + name + "' must be a number";
    return false;
  }
  out = it->get<double>();
  if (!std::isfinite(out)) {
    why = std::string("field '") + name + "' must be finite";
    return false;
  }
  return true;
}

}  // namespace

StationServer::StationServer(Station& station, std::mutex& lock, std::function<TimeNs()> now,
                             const UserFile* users, ReplayControl* replay, ServerConfig cfg)
    : station_(station),
      lock_(lock),
      now_(std::move(now)),
      users_(users),
      replay_(replay),
      cfg_(std::move(cfg)),
      http_(std::make_unique<httplib::Server>()) {
  routes();
}

StationServer::~StationServer() {
  stop();
}

bool StationServer::bind(std::string& why) {
  if (cfg_.port == 0) {
    bound_port_ = http_->bind_to_any_port(cfg_.address);
  } else {
    bound_port_ = http_->bind_to_port(cfg_.address, cfg_.port) ? cfg_.port : -1;
  }
  if (bound_port_ <= 0) {
    why = "cannot listen on " + cfg_.address + ":" + std::to_string(cfg_.port) +
          " (address in use or not this host's)";
    return false;
  }
  return true;
}

void StationServer::serve() {
  (void)http_->listen_after_bind();
}

void StationServer::stop() {
  stopping_ = true;
  event_cv_.notify_all();
  http_->stop();
}

void StationServer::cycle_done() {
  {
    const std::lock_guard<std::mutex> g(event_mutex_);
    ++cycle_seq_;
  }
  event_cv_.notify_all();
}

std::string StationServer::state_json(const std::string& user, bool with_history) {
  const std::lock_guard<std::mutex> g(lock_);
  json j = station_.live_json(now_());
  j["user"] = user.empty() ? json(nullptr) : json(user);
  j["login_available"] = users_ != nullptr && users_->size() > 0U;
  if (replay_ != nullptr && replay_->enabled) {
    const auto s = [](TimeNs t) { return static_cast<double>(t) / static_cast<double>(kNsPerS); };
    j["replay"] = {{"file", replay_->file},       {"speed", replay_->speed},
                   {"paused", replay_->paused},   {"start_s", s(replay_->start_ns)},
                   {"end_s", s(replay_->end_ns)}, {"time_s", s(replay_->now_ns)}};
  } else {
    j["replay"] = nullptr;
  }
  j["station_counters"] = {{"requests", counters_.requests.load()},
                           {"bad_request", counters_.bad_request.load()},
                           {"unauthorised", counters_.unauthorised.load()},
                           {"forbidden", counters_.forbidden.load()},
                           {"not_found", counters_.not_found.load()},
                           {"conflict", counters_.conflict.load()},
                           {"too_large", counters_.too_large.load()},
                           {"rate_limited", counters_.rate_limited.load()},
                           {"event_clients_refused", counters_.event_clients_refused.load()},
                           {"handler_exceptions", counters_.handler_exceptions.load()},
                           {"logins", counters_.logins.load()},
                           {"login_failures", counters_.login_failures.load()}};
  if (with_history) {
    j["history"] = station_.history_json();
  }
  return j.dump();
}

void StationServer::routes() {
  httplib::Server& s = *http_;
  s.new_task_queue = [] { return new httplib::ThreadPool(24); };
  s.set_payload_max_length(cfg_.max_body_bytes);
  s.set_read_timeout(5, 0);
  s.set_write_timeout(5, 0);
  s.set_keep_alive_max_count(100);
  s.set_pre_routing_handler([this](const httplib::Request&, httplib::Response& res) {
    ++counters_.requests;
    res.set_header("X-Content-Type-Options", "nosniff");
    res.set_header("X-Frame-Options", "DENY");
    res.set_header("Referrer-Policy", "no-referrer");
    res.set_header("Content-Security-Policy",
                   "default-src 'self'; img-src 'self' data:; frame-ancestors 'none'");
    res.set_header("Cache-Control", "no-store");
    return httplib::Server::HandlerResponse::Unhandled;
  });
  // Every 4xx / 5xx response passes here (cpp-httplib calls the error handler for each, whoever
  // set the status): the one place the refusals are counted.
  s.set_error_handler([this](const httplib::Request&, httplib::Response& res) {
    switch (res.status) {
      case 400:
        ++counters_.bad_request;
        break;
      case 401:
        ++counters_.unauthorised;
        break;
      case 403:
        ++counters_.forbidden;
        break;
      case 404:
        ++counters_.not_found;
        break;
      case 409:
        ++counters_.conflict;
        break;
      case 413:
        ++counters_.too_large;
        break;
      case 429:
        ++counters_.rate_limited;
        break;
      default:
        break;
    }
    if (res.body.empty()) {
      res.set_content(json{{"error", res.status == 404   ? "no such page"
                                     : res.status == 413 ? "request too large"
                                                         : "refused"}}
                          .dump(),
                      "application/json");
    }
  });
  s.set_exception_handler(
      [this](const httplib::Request&, httplib::Response& res, const std::exception_ptr& ep) {
        ++counters_.handler_exceptions;
        std::string what = "internal error";
        try {
          std::rethrow_exception(ep);
        } catch (const std::exception& e) {
          what = e.what();
        } catch (...) {
        }
        answer_error(res, 500, what);
      });

  const auto asset = [](const httplib::Request& req, httplib::Response& res) {
    const WebAsset* a = find_web_asset(req.path);
    if (a == nullptr) {
      res.status = 404;
      return;
    }
    res.set_content(a->body.data(), a->body.size(), std::string(a->mime));
  };
  s.Get("/", asset);
  s.Get("/station.js", asset);
  s.Get("/station.css", asset);

  s.Get("/api/vessel", [this](const httplib::Request&, httplib::Response& res) {
    const std::lock_guard<std::mutex> g(lock_);
    res.set_content(station_.vessel_json().dump(), "application/json");
  });

  s.Get("/api/state", [this](const httplib::Request& req, httplib::Response& res) {
    std::string user;
    {
      const std::lock_guard<std::mutex> g(login_mutex_);
      user = sessions_.user_of(session_token(req), SteadyClock::now()).value_or("");
    }
    res.set_content(state_json(user, true), "application/json");
  });

  s.Get("/api/events", [this](const httplib::Request& req, httplib::Response& res) {
    {
      const std::lock_guard<std::mutex> g(event_mutex_);
      if (event_clients_ >= cfg_.max_event_clients) {
        ++counters_.event_clients_refused;
        answer_error(res, 503, "too many event streams open");
        return;
      }
      ++event_clients_;
    }
    const std::string token = session_token(req);
    res.set_header("X-Accel-Buffering", "no");
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, token](std::size_t /*offset*/, httplib::DataSink& sink) {
          auto last_history = SteadyClock::now() - cfg_.history_period;
          std::uint64_t seen = 0U;
          while (!stopping_) {
            {
              std::unique_lock<std::mutex> g(event_mutex_);
              (void)event_cv_.wait_for(g, cfg_.live_period,
                                       [&] { return stopping_ || cycle_seq_ != seen; });
              seen = cycle_seq_;
            }
            if (stopping_) {
              break;
            }
            std::string user;
            {
              const std::lock_guard<std::mutex> g(login_mutex_);
              user = sessions_.user_of(token, SteadyClock::now()).value_or("");
            }
            const auto now = SteadyClock::now();
            const bool history = now - last_history >= cfg_.history_period;
            if (history) {
              last_history = now;
            }
            const std::string msg = std::string("event: ") + (history ? "full" : "live") +
                                    "\ndata: " + state_json(user, history) + "\n\n";
            if (!sink.write(msg.data(), msg.size())) {
              break;
            }
            // At most one event per live period, whatever the cycle rate (a 50x replay).
            std::this_thread::sleep_for(cfg_.live_period);
          }
          sink.done();
          return true;
        },
        [this](bool /*success*/) {
          const std::lock_guard<std::mutex> g(event_mutex_);
          --event_clients_;
        });
  });

  s.Post("/api/login", [this](const httplib::Request& req, httplib::Response& res) {
    json body;
    if (!json_body(req, res, body)) {
      return;
    }
    const auto name = body.find("user");
    const auto pass = body.find("password");
    if (name == body.end() || !name->is_string() || pass == body.end() || !pass->is_string()) {
      answer_error(res, 400, "fields 'user' and 'password' must be strings");
      return;
    }
    if (users_ == nullptr || users_->size() == 0U) {
      answer_error(res, 403, "this station has no users file (--users): nobody can log in");
      return;
    }
    int wait = 0;
    {
      const std::lock_guard<std::mutex> g(login_mutex_);
      wait = limiter_.wait_s(req.remote_addr, SteadyClock::now());
    }
    if (wait > 0) {
      res.set_header("Retry-After", std::to_string(wait));
      answer_error(res, 429, "too many login attempts: wait " + std::to_string(wait) + " s");
      return;
    }
    const bool ok = users_->verify(name->get<std::string>(), pass->get<std::string>());
    const std::lock_guard<std::mutex> g(login_mutex_);
    if (!ok) {
      limiter_.failed(req.remote_addr, SteadyClock::now());
      ++counters_.login_failures;
      answer_error(res, 401, "wrong user name or password");
      return;
    }
    limiter_.succeeded(req.remote_addr);
    ++counters_.logins;
    const std::string token = sessions_.open(name->get<std::string>(), SteadyClock::now());
    res.set_header("Set-Cookie",
                   std::string(kCookie) + "=" + token + "; HttpOnly; SameSite=Strict; Path=/");
    res.set_content(json{{"user", name->get<std::string>()}}.dump(), "application/json");
  });

  s.Post("/api/logout", [this](const httplib::Request& req, httplib::Response& res) {
    {
      const std::lock_guard<std::mutex> g(login_mutex_);
      sessions_.close(session_token(req));
    }
    res.set_header("Set-Cookie",
                   std::string(kCookie) + "=; HttpOnly; SameSite=Strict; Path=/; Max-Age=0");
    res.set_content("{}", "application/json");
  });

  s.Post("/api/command", [this](const httplib::Request& req, httplib::Response& res) {
    json body;
    if (!json_body(req, res, body)) {
      return;
    }
    const std::string token = session_token(req);
    std::string user;
    {
      const std::lock_guard<std::mutex> g(login_mutex_);
      user = sessions_.user_of(token, SteadyClock::now()).value_or("");
      if (!user.empty()) {
        Bucket& b = command_buckets_[token];
        const auto now = SteadyClock::now();
        if (b.last == SteadyClock::time_point{}) {
          b.tokens = cfg_.command_burst;
        } else {
          b.tokens =
              std::min<double>(cfg_.command_burst,
                               b.tokens + cfg_.commands_per_second *
                                              std::chrono::duration<double>(now - b.last).count());
        }
        b.last = now;
        if (b.tokens < 1.0) {
          res.set_header("Retry-After", "1");
          answer_error(res, 429,
                       "too many commands: at most " + std::to_string(cfg_.commands_per_second) +
                           " a second");
          return;
        }
        b.tokens -= 1.0;
        if (command_buckets_.size() > 2U * SessionTable::kMaxSessions) {
          command_buckets_.erase(command_buckets_.begin());
        }
      }
    }
    if (user.empty()) {
      answer_error(res, 401, "log in to command: a viewer sees but cannot command");
      return;
    }
    const auto action = body.find("action");
    if (action == body.end() || !action->is_string()) {
      answer_error(res, 400, "field 'action' must be a string");
      return;
    }
    const std::string a = action->get<std::string>();
    CommandRequest c;
    std::string why;
    if (a == "engage") {
      c.action = CommandAction::kEngage;
    } else if (a == "standby") {
      c.action = CommandAction::kStandby;
    } else if (a == "setpoint" || a == "offset") {
      c.action = a == "setpoint" ? CommandAction::kSetpoint : CommandAction::kOffset;
      if (!number_field(body, "north_m", c.north_m, why) ||
          !number_field(body, "east_m", c.east_m, why) ||
          !number_field(body, "heading_deg", c.heading_deg, why)) {
        answer_error(res, 400, why);
        return;
      }
    } else if (a == "ack") {
      const auto all = body.find("all");
      if (all != body.end() && all->is_boolean() && all->get<bool>()) {
        c.action = CommandAction::kAckAll;
      } else {
        c.action = CommandAction::kAck;
        const auto alert = body.find("alert");
        if (alert == body.end() || !alert->is_string()) {
          answer_error(res, 400, "field 'alert' must be an alert name (or 'all': true)");
          return;
        }
        bool found = false;
        for (std::size_t b = 0; b < app::kAlarmCount; ++b) {
          if (alert->get<std::string>() == app::alarm_bit_name(b)) {
            c.alarm_bit = static_cast<std::uint8_t>(b);
            found = true;
          }
        }
        if (!found) {
          answer_error(res, 400, "no alert named '" + alert->get<std::string>() + "'");
          return;
        }
        const auto unit = body.find("unit");
        if (unit != body.end() && !unit->is_null()) {
          if (!unit->is_number_integer() || unit->get<long>() < 1 || unit->get<long>() > 32) {
            answer_error(res, 400, "field 'unit' must be a unit number from 1 (or null)");
            return;
          }
          c.unit = static_cast<std::uint8_t>(unit->get<long>() - 1);
        }
      }
    } else {
      answer_error(res, 400, "action '" + a + "' is not engage, standby, setpoint, offset or ack");
      return;
    }
    SubmitResult r;
    {
      const std::lock_guard<std::mutex> g(lock_);
      r = station_.submit(c, user, now_());
    }
    if (!r.sent) {
      answer_error(res, r.http_status, r.message);
      return;
    }
    res.status = r.http_status;
    res.set_content(json{{"id", r.id}, {"text", r.message}, {"state", "pending"}}.dump(),
                    "application/json");
  });

  s.Post("/api/replay", [this](const httplib::Request& req, httplib::Response& res) {
    json body;
    if (!json_body(req, res, body)) {
      return;
    }
    const std::lock_guard<std::mutex> g(lock_);
    if (replay_ == nullptr || !replay_->enabled) {
      answer_error(res, 409, "not a replay: the station is on a live bus");
      return;
    }
    std::string why;
    if (body.contains("speed")) {
      double v = 0.0;
      if (!number_field(body, "speed", v, why) || v < 1.0 || v > 50.0) {
        answer_error(res, 400, why.empty() ? "speed must be 1 to 50" : why);
        return;
      }
      replay_->speed = v;
    }
    if (body.contains("paused")) {
      if (!body["paused"].is_boolean()) {
        answer_error(res, 400, "field 'paused' must be true or false");
        return;
      }
      replay_->paused = body["paused"].get<bool>();
    }
    if (body.contains("time_s")) {
      double t = 0.0;
      if (!number_field(body, "time_s", t, why)) {
        answer_error(res, 400, why);
        return;
      }
      const auto ns = static_cast<TimeNs>(std::llround(t * 1e9));
      replay_->seek_ns = std::clamp(ns, replay_->start_ns, replay_->end_ns);
    }
    res.set_content("{}", "application/json");
  });
}

}  // namespace dp::station
