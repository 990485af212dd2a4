/// `ambidex log info | echo | compare`: what an MCAP recording holds, its messages as JSON, and
/// where two recordings first differ (docs/recording.md).
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "framework/common/error.hpp"
#include "framework/msgs/cdr.hpp"
#include "framework/msgs/codec.hpp"
#include "framework/recording/mcap/reader.hpp"
#include "tools/ambidex/command.hpp"
#include "tools/ambidex/number_option.hpp"
#include "tools/ambidex/plugin_message_types.hpp"

namespace ambidex::tools {
namespace {

namespace mcap = recording::mcap;

/// Schemas, channels and per-channel counts: from the summary, or by a scan when the file has
/// none (a recording that was cut short).
struct Contents {
  std::map<std::uint16_t, mcap::Schema> schemas;
  std::map<std::uint16_t, mcap::Channel> channels;
  mcap::Statistics statistics;
  std::uint64_t compressed_bytes = 0;    ///< chunk records as stored (summary only)
  std::uint64_t uncompressed_bytes = 0;  ///< the same records uncompressed
  std::optional<mcap::ScanResult> scan;  ///< set when the summary was missing
};

Contents ReadContents(const mcap::Reader& reader) {
  Contents c;
  if (auto summary = reader.ReadSummary()) {
    for (auto& s : summary->schemas)
      c.schemas[s.id] = std::move(s);
    for (auto& ch : summary->channels)
      c.channels[ch.id] = std::move(ch);
    c.statistics = summary->statistics;
    for (const auto& ci : summary->chunk_indexes) {
      c.compressed_bytes += ci.compressed_size;
      c.uncompressed_bytes += ci.uncompressed_size;
    }
    return c;
  }
  mcap::Reader::Visitor v;
  v.schema = [&](const mcap::Schema& s) { c.schemas[s.id] = s; };
  v.channel = [&](const mcap::Channel& ch) { c.channels[ch.id] = ch; };
  v.message = [&](const mcap::MessageView& m) {
    auto& st = c.statistics;
    if (st.message_count == 0 || m.log_time < st.message_start_time)
      st.message_start_time = m.log_time;
    if (st.message_count == 0 || m.log_time > st.message_end_time) st.message_end_time = m.log_time;
    ++st.message_count;
    ++st.channel_message_counts[m.channel_id];
  };
  c.scan = reader.Scan(v);
  c.statistics.chunk_count = static_cast<std::uint32_t>(c.scan->chunks);
  return c;
}

int Info(const std::string& file, bool json) {
  const mcap::Reader reader(file);
  const Contents c = ReadContents(reader);
  const auto& st = c.statistics;
  const double duration_s =
      st.message_count > 1 ? static_cast<double>(st.message_end_time - st.message_start_time) * 1e-9
                           : 0.0;
  nlohmann::json channels = nlohmann::json::array();
  for (const auto& [id, ch] : c.channels) {
    const auto count = st.channel_message_counts.count(id) ? st.channel_message_counts.at(id) : 0;
    const auto schema = c.schemas.find(ch.schema_id);
    channels.push_back({{"id", id},
                        {"topic", ch.topic},
                        {"type", schema != c.schemas.end() ? schema->second.name : ""},
                        {"message_encoding", ch.message_encoding},
                        {"messages", count},
                        {"metadata", ch.metadata}});
  }
  nlohmann::json out{{"file", file},
                     {"library", reader.library()},
                     {"bytes", reader.file_size()},
                     {"messages", st.message_count},
                     {"chunks", st.chunk_count},
                     {"start_time_ns", st.message_start_time},
                     {"end_time_ns", st.message_end_time},
                     {"duration_s", duration_s},
                     {"closed", !c.scan.has_value()},
                     {"channels", channels}};
  if (c.scan) {
    out["valid_bytes"] = c.scan->valid_bytes;
  } else {
    out["chunk_bytes"] = {{"compressed", c.compressed_bytes},
                          {"uncompressed", c.uncompressed_bytes}};
  }
  if (json) {
    std::printf("%s\n", out.dump(2).c_str());
    return kExitOk;
  }
  std::printf("file:      %s (%llu bytes)\nlibrary:   %s\n", file.c_str(),
              static_cast<unsigned long long>(reader.file_size()), reader.library().c_str());
  std::printf("messages:  %llu in %u chunks over %.3f s\n",
              static_cast<unsigned long long>(st.message_count), st.chunk_count, duration_s);
  if (c.scan) {
    std::printf("summary:   none (the recording was not closed); read up to byte %llu\n",
                static_cast<unsigned long long>(c.scan->valid_bytes));
  } else if (c.compressed_bytes > 0) {
    std::printf(
        "chunks:    %llu bytes stored, %llu uncompressed (%.1fx)\n",
        static_cast<unsigned long long>(c.compressed_bytes),
        static_cast<unsigned long long>(c.uncompressed_bytes),
        static_cast<double>(c.uncompressed_bytes) / static_cast<double>(c.compressed_bytes));
  }
  std::printf("channels:\n");
  for (const auto& ch : channels) {
    const double hz = duration_s > 0 ? ch["messages"].get<double>() / duration_s : 0.0;
    std::printf("  (%d) %-28s %8llu msgs %9.1f Hz  %s\n", ch["id"].get<int>(),
                ch["topic"].get<std::string>().c_str(), ch["messages"].get<unsigned long long>(),
                hz, ch["type"].get<std::string>().c_str());
  }
  return kExitOk;
}

int Echo(const std::string& file, const std::string& topic, long long limit) {
  const mcap::Reader reader(file);
  std::map<std::uint16_t, std::string> schema_names;
  std::map<std::uint16_t, std::pair<const msgs::MessageCodec*, void*>> decoders;
  bool found = false;
  long long printed = 0;
  struct Free {
    std::map<std::uint16_t, std::pair<const msgs::MessageCodec*, void*>>& d;
    ~Free() {
      for (auto& [id, cs] : d)
        msgs::FreeSample(*cs.first, cs.second);
    }
  } free_samples{decoders};
  mcap::Reader::Visitor v;
  v.schema = [&](const mcap::Schema& s) { schema_names[s.id] = s.name; };
  v.channel = [&](const mcap::Channel& ch) {
    if (ch.topic != topic || decoders.count(ch.id)) return;
    found = true;
    const std::string& type = schema_names[ch.schema_id];
    const msgs::MessageCodec* codec = FindMessageType(type);
    if (codec == nullptr)
      throw InputError(fmt::format("{}: topic '{}' has type '{}', which this build does not know",
                                   file, topic, type));
    decoders[ch.id] = {codec, msgs::AllocSample(*codec)};
  };
  v.message = [&](const mcap::MessageView& m) {
    const auto it = decoders.find(m.channel_id);
    if (it == decoders.end() || (limit > 0 && printed >= limit)) return;
    const auto [codec, sample] = it->second;
    msgs::DecodeCdr(*codec, m.data, sample);
    std::printf("{\"log_time\": %llu, \"publish_time\": %llu, \"sequence\": %u, \"message\": %s}\n",
                static_cast<unsigned long long>(m.log_time),
                static_cast<unsigned long long>(m.publish_time), m.sequence,
                codec->ToJson(sample).c_str());
    ++printed;
  };
  reader.Scan(v);
  if (!found) throw InputError(fmt::format("{}: no topic '{}' in the recording", file, topic));
  return kExitOk;
}

/// Every message of each channel, in channel order: type and payloads, by topic.
struct TopicMessages {
  std::string type;
  std::vector<std::vector<std::uint8_t>> payloads;
};
std::map<std::string, TopicMessages> ReadByTopic(const std::string& file) {
  std::map<std::uint16_t, std::string> schema_names;
  std::map<std::uint16_t, std::string> topic_of;
  std::map<std::string, TopicMessages> out;
  mcap::Reader::Visitor v;
  v.schema = [&](const mcap::Schema& s) { schema_names[s.id] = s.name; };
  v.channel = [&](const mcap::Channel& c) {
    topic_of[c.id] = c.topic;
    out[c.topic].type = schema_names[c.schema_id];
  };
  v.message = [&](const mcap::MessageView& m) {
    out[topic_of.at(m.channel_id)].payloads.emplace_back(m.data.begin(), m.data.end());
  };
  mcap::Reader(file).Scan(v);
  return out;
}

std::string AsJson(const std::string& type, const std::vector<std::uint8_t>& cdr) {
  const msgs::MessageCodec* codec = FindMessageType(type);
  if (codec == nullptr) return "(a type this build does not know)";
  void* sample = msgs::AllocSample(*codec);
  std::string out;
  try {
    msgs::DecodeCdr(*codec, cdr, sample);
    out = codec->ToJson(sample);
  } catch (const InputError& e) {
    out = fmt::format("(not valid CDR: {})", e.what());
  }
  msgs::FreeSample(*codec, sample);
  return out;
}

/// Compares the messages of each topic both files hold (or of `topics`), in order, byte for byte,
/// over the messages both have; prints the first divergence of each topic.
int Compare(const std::string& a_file, const std::string& b_file, std::vector<std::string> topics) {
  const auto a = ReadByTopic(a_file);
  const auto b = ReadByTopic(b_file);
  if (topics.empty()) {
    for (const auto& [topic, m] : a)
      if (b.count(topic)) topics.push_back(topic);
  }
  int diverged = 0;
  for (const std::string& topic : topics) {
    if (!a.count(topic) || !b.count(topic))
      throw InputError(
          fmt::format("topic '{}' is not in {}", topic, a.count(topic) ? b_file : a_file));
    const TopicMessages& ta = a.at(topic);
    const TopicMessages& tb = b.at(topic);
    const std::size_t n = std::min(ta.payloads.size(), tb.payloads.size());
    std::size_t i = 0;
    while (i < n && ta.payloads[i] == tb.payloads[i])
      ++i;
    if (i == n) {
      std::printf("%-30s same (%zu messages; %zu and %zu in the files)\n", topic.c_str(), n,
                  ta.payloads.size(), tb.payloads.size());
      continue;
    }
    ++diverged;
    std::printf("%-30s differs at message %zu of %zu:\n  %s\n  %s\n", topic.c_str(), i, n,
                AsJson(ta.type, ta.payloads[i]).c_str(), AsJson(tb.type, tb.payloads[i]).c_str());
  }
  return diverged == 0 ? kExitOk : kExitFailed;
}

void Setup(CLI::App& root, int& exit_code) {
  CLI::App* log = root.add_subcommand("log", "Read MCAP recordings: info, echo, compare");
  log->require_subcommand(1);

  auto info_file = std::make_shared<std::string>();
  auto info_json = std::make_shared<bool>(false);
  CLI::App* info = log->add_subcommand("info", "Summarize a recording: messages, channels, time");
  info->add_option("FILE", *info_file, "the MCAP file")->required();
  info->add_flag("--json", *info_json, "print JSON");
  info->callback([=, &exit_code] { exit_code = Info(*info_file, *info_json); });

  auto echo_file = std::make_shared<std::string>();
  auto echo_topic = std::make_shared<std::string>();
  auto echo_limit = std::make_shared<long long>(0);
  CLI::App* echo =
      log->add_subcommand("echo", "Print a topic's messages, one JSON object per line");
  echo->add_option("FILE", *echo_file, "the MCAP file")->required();
  echo->add_option("TOPIC", *echo_topic, "the topic")->required();
  AddNumber(*echo, "--count", *echo_limit, "print at most N messages (default: all)",
            InRange<long long>(1, 1'000'000'000'000LL));
  echo->callback([=, &exit_code] { exit_code = Echo(*echo_file, *echo_topic, *echo_limit); });

  auto cmp_a = std::make_shared<std::string>();
  auto cmp_b = std::make_shared<std::string>();
  auto cmp_topics = std::make_shared<std::vector<std::string>>();
  CLI::App* compare = log->add_subcommand(
      "compare",
      "Compare two recordings topic by topic, byte for byte; print each first divergence");
  compare->add_option("A", *cmp_a, "the first MCAP file")->required();
  compare->add_option("B", *cmp_b, "the second MCAP file")->required();
  compare->add_option("--topics", *cmp_topics, "compare only these topics (default: all both hold)")
      ->expected(1, -1);
  compare->callback([=, &exit_code] { exit_code = Compare(*cmp_a, *cmp_b, *cmp_topics); });
}

}  // namespace
}  // namespace ambidex::tools

AMBIDEX_COMMAND(log, ambidex::tools::Setup);
