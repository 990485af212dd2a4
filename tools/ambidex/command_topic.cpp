/// `ambidex topic list | echo TOPIC | pub TOPIC YAML | hz TOPIC`: DDS introspection of a running
/// graph (on --domain, default $AMBIDEX_DOMAIN_ID or 0). The message type of a topic comes from
/// discovery (or --type); every Ambidex message type is known (framework/msgs/codec.hpp).
/// Exit codes: 0 ok; 1 nothing received / no such topic within the timeout; 2 bad input.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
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

namespace ambidex::tools {
namespace {

using namespace std::chrono_literals;

std::atomic<bool> g_stop{false};
extern "C" void StopTopicOnSignal(int) {
  g_stop.store(true);
}

struct SignalScope {
  SignalScope() {
    g_stop = false;
    struct sigaction sa {};
    sa.sa_handler = StopTopicOnSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
  }
  ~SignalScope() {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
  }
  struct sigaction old_int {};
  struct sigaction old_term {};
};

struct Common {
  int domain = -1;
  std::string type;
  double timeout_s = 5.0;
};

std::uint32_t Domain(int option) {
  if (option >= 0) return static_cast<std::uint32_t>(option);
  if (const char* env = std::getenv("AMBIDEX_DOMAIN_ID"))
    return static_cast<std::uint32_t>(std::atoi(env));
  return 0;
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
    if (!type.empty() || std::chrono::steady_clock::now() >= deadline || g_stop) break;
    std::this_thread::sleep_for(10ms);
  }
  if (type.empty()) return nullptr;
  const msgs::MessageCodec* codec = msgs::FindCodec(type);
  if (codec == nullptr) {
    std::string known;
    for (const auto& k : msgs::AllCodecs())
      known += std::string(known.empty() ? "" : ", ") + k.type_name;
    throw InputError(
        fmt::format("topic '{}': unknown message type '{}' (known: {})", topic, type, known));
  }
  return codec;
}

void AddCommon(CLI::App* cmd, Common& c) {
  cmd->add_option("--domain", c.domain, "DDS domain id (default: $AMBIDEX_DOMAIN_ID or 0)");
  cmd->add_option("--type", c.type,
                  "message type, e.g. ambidex::msgs::Counter (default: discovered)");
  cmd->add_option("--timeout", c.timeout_s, "seconds to wait for the topic / messages (default 5)");
}

int List(const Common& c, bool as_json, double wait_s) {
  transport::Participant participant(Domain(c.domain));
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
  transport::Participant participant(Domain(c.domain));
  transport::Discovery discovery(participant);
  component::Qos qos = component::Qos::Reliable(100);
  const msgs::MessageCodec* codec = Resolve(discovery, topic, c, &qos);
  if (codec == nullptr) {
    std::cerr << fmt::format("topic '{}' not found within {} s\n", topic, c.timeout_s);
    return kExitFailed;
  }
  qos.depth = 100;
  transport::ReaderBase reader(participant, codec->descriptor, topic, qos);
  int received = 0;
  auto last = std::chrono::steady_clock::now();
  struct Ctx {
    const msgs::MessageCodec* codec;
    bool json;
    int* received;
  } ctx{codec, as_json, &received};
  while (!g_stop && (count <= 0 || received < count)) {
    const int n = reader.TakeRaw(
        count <= 0 ? 64 : count - received,
        [](const void* sample, void* p) {
          auto* x = static_cast<Ctx*>(p);
          const std::string text = x->codec->to_json(sample);
          if (x->json) {
            std::cout << text << "\n";
          } else {
            std::cout << nlohmann::json::parse(text).dump(2) << "\n---\n";
          }
          ++*x->received;
        },
        &ctx);
    std::cout.flush();
    if (n > 0) last = std::chrono::steady_clock::now();
    if (count > 0 && std::chrono::steady_clock::now() - last > Seconds(c.timeout_s)) break;
    if (n == 0) std::this_thread::sleep_for(1ms);
  }
  return count > 0 && received < count ? kExitFailed : kExitOk;
}

int Pub(const std::string& topic, const std::string& text, const Common& c, int count,
        double rate) {
  if (count < 1) throw InputError("--count must be >= 1");
  if (!(rate > 0)) throw InputError("--rate must be > 0");
  SignalScope signals;
  transport::Participant participant(Domain(c.domain));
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
  codec->from_yaml(text, sample);
  // Reliable + transient-local offers the most: it matches every reader's request.
  transport::WriterBase writer(participant, codec->descriptor, topic,
                               {component::Reliability::kReliable,
                                component::Durability::kTransientLocal, std::max(count, 1)});
  writer.WaitForReaders(1, Seconds(c.timeout_s));
  const auto period = Seconds(1.0 / rate);
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < count && !g_stop; ++i) {
    writer.WriteRaw(sample);
    std::cerr << fmt::format("published {} to '{}'\n", codec->to_json(sample), topic);
    next += period;
    if (i + 1 < count) std::this_thread::sleep_until(next);
  }
  std::this_thread::sleep_for(100ms);  // let reliable delivery finish before deleting the writer
  return kExitOk;
}

int Hz(const std::string& topic, const Common& c, double window_s, int windows) {
  if (!(window_s > 0)) throw InputError("--window must be > 0");
  SignalScope signals;
  transport::Participant participant(Domain(c.domain));
  transport::Discovery discovery(participant);
  component::Qos qos = component::Qos::BestEffort(100);
  const msgs::MessageCodec* codec = Resolve(discovery, topic, c, nullptr);
  if (codec == nullptr) {
    std::cerr << fmt::format("topic '{}' not found within {} s\n", topic, c.timeout_s);
    return kExitFailed;
  }
  transport::ReaderBase reader(participant, codec->descriptor, topic, qos);
  std::uint64_t total = 0;
  for (int w = 0; (windows <= 0 || w < windows) && !g_stop; ++w) {
    const auto start = std::chrono::steady_clock::now();
    std::uint64_t n = 0;
    while (std::chrono::steady_clock::now() - start < Seconds(window_s) && !g_stop) {
      const int got = reader.TakeRaw(
          1000, [](const void*, void*) {}, nullptr);
      n += static_cast<std::uint64_t>(got);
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
  list->add_option("--domain", common_list->domain,
                   "DDS domain id (default: $AMBIDEX_DOMAIN_ID or 0)");
  list->add_option("--wait", *list_wait, "seconds to let discovery run (default 1)");
  list->add_flag("--json", *list_json, "print a JSON array");
  list->callback([=, &exit_code] { exit_code = List(*common_list, *list_json, *list_wait); });

  auto common_echo = std::make_shared<Common>();
  auto echo_topic = std::make_shared<std::string>();
  auto echo_count = std::make_shared<int>(0);
  auto echo_json = std::make_shared<bool>(false);
  CLI::App* echo = topic->add_subcommand("echo", "Print the messages on a topic");
  echo->add_option("TOPIC", *echo_topic, "the topic")->required();
  echo->add_option("--count", *echo_count, "stop after N messages (default: until Ctrl-C)");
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
  pub->add_option("--count", *pub_count, "how many times (default 1)");
  pub->add_option("--rate", *pub_rate, "messages per second (default 1)");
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
  hz->add_option("--window", *hz_window, "seconds per measurement (default 1)");
  hz->add_option("--windows", *hz_windows, "stop after N windows (default: until Ctrl-C)");
  AddCommon(hz, *common_hz);
  hz->callback([=, &exit_code] { exit_code = Hz(*hz_topic, *common_hz, *hz_window, *hz_windows); });
}

}  // namespace
}  // namespace ambidex::tools

AMBIDEX_COMMAND(topic, ambidex::tools::Setup);
