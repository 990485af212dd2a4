/// `ambidex topic list | echo TOPIC | pub TOPIC YAML | hz TOPIC`: DDS introspection of a running
/// graph (on --domain, default $AMBIDEX_DOMAIN_ID or 0). The message type of a topic comes from
/// discovery (or --type); every Ambidex message type is known (framework/msgs/codec.hpp).
/// A --type that differs from the type the topic's endpoints have is bad input (exit 2, both
/// types named), and `pub` publishes only once a reader has matched: a message that would
/// reach no one is exit 1, not a success.
/// With --security DIR (and --identity NAME, default the whole graph's) the command joins a graph
/// secured with DDS Security as that identity.
/// Exit codes: 0 ok; 1 nothing received / no reader or no such topic within the timeout; 2 bad
/// input.
#include <atomic>
#include <chrono>
#include <climits>
#include <csignal>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "framework/common/error.hpp"
#include "framework/msgs/codec.hpp"
#include "framework/runtime/transport/discovery.hpp"
#include "framework/runtime/transport/participant.hpp"
#include "framework/runtime/transport/publisher.hpp"
#include "framework/runtime/transport/subscriber.hpp"
#include "tools/ambidex/command.hpp"
#include "tools/ambidex/domain_option.hpp"
#include "tools/ambidex/plugin_message_types.hpp"
#include "tools/ambidex/signal_scope.hpp"

namespace ambidex::tools {
namespace {

using namespace std::chrono_literals;

struct Common {
  int domain = -1;
  std::string type;
  double timeout_s = 5.0;
  std::string security;  ///< a directory of `ambidex security init`; "": an unsecured participant
  std::string identity = transport::kWholeGraphIdentity;
};

// The security files of --security/--identity, or none.
std::optional<transport::SecurityFiles> Security(const Common& c) {
  if (c.security.empty()) return std::nullopt;
  return transport::SecurityFilesIn(c.security, c.identity);
}

void AddJoinOptions(CLI::App* cmd, Common& c) {
  AddDomainOption(*cmd, c.domain, "DDS domain id (default: $AMBIDEX_DOMAIN_ID or 0)");
  cmd->add_option("--security", c.security,
                  "join a secured graph with an identity of this directory (ambidex security "
                  "init)");
  cmd->add_option("--identity", c.identity,
                  "the identity to use with --security (default: the whole graph's, which may "
                  "read every topic)");
}

std::chrono::nanoseconds Seconds(double s) {
  return std::chrono::nanoseconds(static_cast<std::int64_t>(s * 1e9));
}

/// The codec and the QoS to use for `topic`: from --type, else from the first discovered
/// endpoint (writers preferred). Returns nullptr when the topic was not seen in time.
const msgs::MessageCodec* Resolve(transport::Discovery& discovery, const std::string& topic,
                                  const Common& c, component::Qos* writer_qos) {
  std::string type = c.type;
  const auto deadline = std::chrono::steady_clock::now() + Seconds(c.timeout_s);
  while (true) {
    for (const auto& e : discovery.Writers()) {
      if (e.topic == topic && !e.local) {
        if (type.empty()) type = e.type_name;
        if (writer_qos) *writer_qos = e.qos;
        break;
      }
    }
    if (type.empty()) {
      for (const auto& e : discovery.Readers())
        if (e.topic == topic && !e.local) type = e.type_name;
    }
    if (!type.empty() || std::chrono::steady_clock::now() >= deadline || StopRequested()) break;
    std::this_thread::sleep_for(10ms);
  }
  if (type.empty()) return nullptr;
  const msgs::MessageCodec* codec = FindMessageType(type);
  if (codec == nullptr) {
    std::string known;
    for (const auto& k : msgs::AllCodecs())
      known += std::string(known.empty() ? "" : ", ") + k.type_name;
    throw InputError(
        fmt::format("topic '{}': unknown message type '{}' (known: {})", topic, type, known));
  }
  return codec;
}

/// Refuses a --type that the topic's endpoints contradict. Discovery takes time and the topic's
/// endpoints may come later, so Check() is called while waiting for a match (at most every
/// 100 ms; a matched endpoint has the same type).
class TypeGuard {
 public:
  TypeGuard(transport::Discovery& discovery, std::string topic, const msgs::MessageCodec& codec)
      : discovery_(discovery), topic_(std::move(topic)), type_(codec.type_name) {}
  /// @throws InputError naming both types when a remote endpoint has `topic` with another type.
  void Check() {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < 100ms) return;
    last_ = now;
    for (const auto& list : {discovery_.Writers(), discovery_.Readers()}) {
      for (const auto& e : list) {
        if (e.topic == topic_ && !e.local && e.type_name != type_) {
          throw InputError(
              fmt::format("topic '{}' carries {}, not {} (--type)", topic_, e.type_name, type_));
        }
      }
    }
  }

 private:
  transport::Discovery& discovery_;
  std::string topic_;
  std::string type_;
  std::chrono::steady_clock::time_point last_{};
};

void AddCommon(CLI::App* cmd, Common& c) {
  AddJoinOptions(cmd, c);
  cmd->add_option("--type", c.type,
                  "message type, e.g. ambidex::msgs::Counter (default: discovered)");
  AddNumber(*cmd, "--timeout", c.timeout_s, "seconds to wait for the topic / messages (default 5)",
            kSeconds);
}

int List(const Common& c, bool as_json, double wait_s) {
  transport::Participant participant(DomainId(c.domain), Security(c));
  transport::Discovery discovery(participant);
  std::this_thread::sleep_for(Seconds(wait_s));  // discovery of remote endpoints
  struct Row {
    std::string type;
    int writers = 0, readers = 0;
  };
  std::map<std::string, Row> rows;
  for (const auto& e : discovery.Writers()) {
    if (e.local) continue;
    rows[e.topic].type = e.type_name;
    ++rows[e.topic].writers;
  }
  for (const auto& e : discovery.Readers()) {
    if (e.local) continue;
    if (rows[e.topic].type.empty()) rows[e.topic].type = e.type_name;
    ++rows[e.topic].readers;
  }
  if (as_json) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& [topic, r] : rows)
      out.push_back(
          {{"topic", topic}, {"type", r.type}, {"writers", r.writers}, {"readers", r.readers}});
    std::cout << out.dump() << "\n";
  } else {
    for (const auto& [topic, r] : rows)
      std::cout << fmt::format("{}  [{}]  writers: {}  readers: {}\n", topic, r.type, r.writers,
                               r.readers);
  }
  return kExitOk;
}

int Echo(const std::string& topic, const Common& c, int count, bool as_json) {
  SignalScope signals;
  transport::Participant participant(DomainId(c.domain), Security(c));
  transport::Discovery discovery(participant);
  component::Qos qos = component::Qos::Reliable(100);
  const msgs::MessageCodec* codec = Resolve(discovery, topic, c, &qos);
  if (codec == nullptr) {
    std::cerr << fmt::format("topic '{}' not found within {} s\n", topic, c.timeout_s);
    return kExitFailed;
  }
  qos.depth = 100;
  transport::ReaderBase reader(participant, codec->descriptor, topic, qos);
  TypeGuard guard(discovery, topic, *codec);
  int received = 0;
  auto last = std::chrono::steady_clock::now();
  struct Ctx {
    const msgs::MessageCodec* codec;
    bool json;
    int* received;
  } ctx{codec, as_json, &received};
  while (!StopRequested() && (count <= 0 || received < count)) {
    const int n = reader.TakeRaw(
        count <= 0 ? 64 : count - received,
        [](const void* sample, void* p) {
          auto* x = static_cast<Ctx*>(p);
          const std::string text = x->codec->ToJson(sample);
          if (x->json) {
            std::cout << text << "\n";
          } else {
            std::cout << nlohmann::json::parse(text).dump(2) << "\n---\n";
          }
          ++*x->received;
        },
        &ctx);
    std::cout.flush();
    if (received == 0 && reader.matched_writers() == 0) guard.Check();
    if (n > 0) last = std::chrono::steady_clock::now();
    if (count > 0 && std::chrono::steady_clock::now() - last > Seconds(c.timeout_s)) break;
    if (n == 0) std::this_thread::sleep_for(1ms);
  }
  if (count > 0 && received < count) {
    std::cerr << fmt::format("topic '{}': received {} of {} messages{}\n", topic, received, count,
                             StopRequested() ? "" : fmt::format(" (none for {} s)", c.timeout_s));
    return kExitFailed;
  }
  return kExitOk;
}

int Pub(const std::string& topic, const std::string& text, const Common& c, int count,
        double rate) {
  SignalScope signals;
  transport::Participant participant(DomainId(c.domain), Security(c));
  transport::Discovery discovery(participant);
  const msgs::MessageCodec* codec = Resolve(discovery, topic, c, nullptr);
  if (codec == nullptr) {
    throw InputError(
        fmt::format("topic '{}': no endpoint found within {} s; give --type", topic, c.timeout_s));
  }
  void* sample = msgs::AllocSample(*codec);
  struct Free {
    const msgs::MessageCodec* codec;
    void* sample;
    ~Free() { msgs::FreeSample(*codec, sample); }
  } free_sample{codec, sample};
  codec->FromYaml(text, sample);
  // Reliable + transient-local offers the most: it matches every reader's request.
  transport::WriterBase writer(participant, codec->descriptor, topic,
                               {component::Reliability::kReliable,
                                component::Durability::kTransientLocal, std::max(count, 1)});
  TypeGuard guard(discovery, topic, *codec);
  const auto deadline = std::chrono::steady_clock::now() + Seconds(c.timeout_s);
  while (writer.matched_readers() == 0) {
    guard.Check();
    if (StopRequested()) return kExitFailed;
    if (std::chrono::steady_clock::now() >= deadline) {
      std::cerr << fmt::format(
          "topic '{}': no reader of {} matched within {} s; nothing published\n", topic,
          codec->type_name, c.timeout_s);
      return kExitFailed;
    }
    std::this_thread::sleep_for(10ms);
  }
  const auto period = Seconds(1.0 / rate);
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < count && !StopRequested(); ++i) {
    writer.WriteRaw(sample);
    std::cerr << fmt::format("published {} to '{}'\n", codec->ToJson(sample), topic);
    next += period;
    if (i + 1 < count) std::this_thread::sleep_until(next);
  }
  std::this_thread::sleep_for(100ms);  // let reliable delivery finish before deleting the writer
  return kExitOk;
}

int Hz(const std::string& topic, const Common& c, double window_s, int windows) {
  SignalScope signals;
  transport::Participant participant(DomainId(c.domain), Security(c));
  transport::Discovery discovery(participant);
  component::Qos qos = component::Qos::BestEffort(100);
  const msgs::MessageCodec* codec = Resolve(discovery, topic, c, nullptr);
  if (codec == nullptr) {
    std::cerr << fmt::format("topic '{}' not found within {} s\n", topic, c.timeout_s);
    return kExitFailed;
  }
  transport::ReaderBase reader(participant, codec->descriptor, topic, qos);
  TypeGuard guard(discovery, topic, *codec);
  std::uint64_t total = 0;
  for (int w = 0; (windows <= 0 || w < windows) && !StopRequested(); ++w) {
    const auto start = std::chrono::steady_clock::now();
    std::uint64_t n = 0;
    while (std::chrono::steady_clock::now() - start < Seconds(window_s) && !StopRequested()) {
      const int got = reader.TakeRaw(
          1000, [](const void*, void*) {}, nullptr);
      n += static_cast<std::uint64_t>(got);
      if (total + n == 0 && reader.matched_writers() == 0) guard.Check();
      if (got == 0) std::this_thread::sleep_for(500us);
    }
    const double dt =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    total += n;
    std::cout << fmt::format("{}: {:.1f} Hz ({} messages in {:.2f} s)\n", topic, n / dt, n, dt);
    std::cout.flush();
  }
  return total > 0 ? kExitOk : kExitFailed;
}

void Setup(CLI::App& root, int& exit_code) {
  CLI::App* topic = root.add_subcommand("topic", "DDS introspection: list, echo, pub, hz");
  topic->require_subcommand(1);

  auto common_list = std::make_shared<Common>();
  auto list_json = std::make_shared<bool>(false);
  auto list_wait = std::make_shared<double>(1.0);
  CLI::App* list = topic->add_subcommand(
      "list", "List the topics seen in the domain with their types and endpoint counts");
  AddJoinOptions(list, *common_list);
  AddNumber(*list, "--wait", *list_wait, "seconds to let discovery run (default 1)", kSeconds);
  list->add_flag("--json", *list_json, "print a JSON array");
  list->callback([=, &exit_code] { exit_code = List(*common_list, *list_json, *list_wait); });

  auto common_echo = std::make_shared<Common>();
  auto echo_topic = std::make_shared<std::string>();
  auto echo_count = std::make_shared<int>(0);
  auto echo_json = std::make_shared<bool>(false);
  CLI::App* echo = topic->add_subcommand("echo", "Print the messages on a topic");
  echo->add_option("TOPIC", *echo_topic, "the topic")->required();
  AddNumber(*echo, "--count", *echo_count, "stop after N messages (default: until Ctrl-C)",
            InRange(1, INT_MAX));
  echo->add_flag("--json", *echo_json, "one JSON object per line");
  AddCommon(echo, *common_echo);
  echo->callback(
      [=, &exit_code] { exit_code = Echo(*echo_topic, *common_echo, *echo_count, *echo_json); });

  auto common_pub = std::make_shared<Common>();
  auto pub_topic = std::make_shared<std::string>();
  auto pub_text = std::make_shared<std::string>();
  auto pub_count = std::make_shared<int>(1);
  auto pub_rate = std::make_shared<double>(1.0);
  CLI::App* pub = topic->add_subcommand("pub", "Publish a message given as YAML, e.g. '{seq: 5}'");
  pub->add_option("TOPIC", *pub_topic, "the topic")->required();
  pub->add_option("YAML", *pub_text, "the message fields as YAML (or JSON)")->required();
  AddNumber(*pub, "--count", *pub_count, "how many times (default 1)", InRange(1, 1'000'000));
  AddNumber(*pub, "--rate", *pub_rate, "messages per second (default 1)", InRange(1e-6, 1e6));
  AddCommon(pub, *common_pub);
  pub->callback([=, &exit_code] {
    exit_code = Pub(*pub_topic, *pub_text, *common_pub, *pub_count, *pub_rate);
  });

  auto common_hz = std::make_shared<Common>();
  auto hz_topic = std::make_shared<std::string>();
  auto hz_window = std::make_shared<double>(1.0);
  auto hz_windows = std::make_shared<int>(0);
  CLI::App* hz = topic->add_subcommand("hz", "Print the message rate of a topic");
  hz->add_option("TOPIC", *hz_topic, "the topic")->required();
  AddNumber(*hz, "--window", *hz_window, "seconds per measurement (default 1)", kSeconds);
  AddNumber(*hz, "--windows", *hz_windows, "stop after N windows (default: until Ctrl-C)",
            InRange(1, INT_MAX));
  AddCommon(hz, *common_hz);
  hz->callback([=, &exit_code] { exit_code = Hz(*hz_topic, *common_hz, *hz_window, *hz_windows); });
}

}  // namespace
}  // namespace ambidex::tools

AMBIDEX_COMMAND(topic, ambidex::tools::Setup);
