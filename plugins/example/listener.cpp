#include "plugins/example/listener.hpp"

#include <spdlog/spdlog.h>

#include "plugins/example/counter_qos.hpp"

namespace example {

using ambidex::component::ReadOnlyNumber;

Listener::Listener(const ambidex::component::ComponentOptions& options) : Component(options) {
  auto rate = ReadOnlyNumber("expected_rate_hz", 10.0, "the rate the report compares against, Hz",
                             0.0, true, 10000.0);
  rate.read_only = false;  // may be set while it runs
  DeclareParam(rate);
  DeclareParam(
      ReadOnlyNumber("report_period_s", 1.0, "period of the log report, s", 0.0, true, 3600.0));
  DeclareInputPort<ambidex_msgs_Counter>("in", "counter", kCounterQos,
                                         [this](const ambidex_msgs_Counter& m) { OnCounter(m); });
  const double period = GetParam<double>("report_period_s");
  DeclarePeriodic(std::chrono::nanoseconds(static_cast<std::int64_t>(period * 1e9)),
                  [this] { Report(); });
}

void Listener::OnCounter(const ambidex_msgs_Counter& msg) {
  const std::uint64_t last = last_seq_.load();
  // The first message counts from seq 0: a Listener that missed the start reports it.
  if (msg.seq != last + 1 && msg.seq != 1) {
    const std::uint64_t missing = msg.seq > last ? msg.seq - last - 1 : 0;
    missing_.fetch_add(missing);
    logger().warn("gap: seq {} after {} ({} missing)", msg.seq, last, missing);
  }
  last_seq_.store(msg.seq);
  received_.fetch_add(1);
}

ambidex::component::CallbackReturn Listener::on_deactivate() {
  logger().info("final: received {}, missing {}, last seq {}", received_.load(), missing_.load(),
                last_seq_.load());
  return ambidex::component::CallbackReturn::kSuccess;
}

void Listener::Report() {
  const auto now = std::chrono::steady_clock::now();
  const std::uint64_t received = received_.load();
  if (last_report_.time_since_epoch().count() != 0) {
    const double dt = std::chrono::duration<double>(now - last_report_).count();
    const double rate = dt > 0 ? static_cast<double>(received - received_at_last_report_) / dt : 0;
    logger().info("received {} (rate {:.1f} Hz, expected {} Hz), missing {}", received, rate,
                  GetParam<double>("expected_rate_hz"), missing_.load());
  }
  last_report_ = now;
  received_at_last_report_ = received;
}

}  // namespace example
