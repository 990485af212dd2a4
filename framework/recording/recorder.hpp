#pragma once
/// @file
/// Records DDS topics into an MCAP file from outside a graph, as one more participant in the
/// domain (compare `ros2 bag record`). Topics appear through discovery: each selected topic that a
/// writer offers gets a reader with that writer's reliability and durability, a schema (its
/// type's IDL, encoding "omgidl") and a channel (message encoding "cdr"). Samples are stored as
/// they came over the wire, undecoded; the log time is the wall-clock time of reception and the
/// publish time the writer's source timestamp.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "framework/recording/mcap/writer.hpp"
#include "framework/runtime/transport/participant.hpp"

namespace ambidex::recording {

struct RecorderOptions {
  /// The topics to record; with `all`, every topic whose type this build knows.
  std::vector<std::string> topics;
  bool all = false;
  mcap::WriterOptions writer;
  /// Topics that start with one of these carry the channel metadata "ground_truth": "true": a
  /// simulator's truth ("sim/"), which a replay of the robot's own inputs leaves out.
  std::vector<std::string> ground_truth_prefixes;
  /// Reader history per topic: how many samples may arrive between two polls (at 10 ms, a topic
  /// may carry up to 100 kHz before a sample is lost).
  std::int32_t depth = 1000;
  /// Run() takes what arrived this often (docs/decisions/023-recorder-polls.md).
  std::chrono::milliseconds poll_period{10};
};

class Recorder {
 public:
  /// Creates the file (see mcap::Writer).
  /// @throws Error when it cannot be created.
  Recorder(const transport::Participant& participant, const std::string& path,
           RecorderOptions options);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Subscribes to the selected topics that discovery now shows a remote writer for. A topic of a
  /// type this build does not know is skipped with one warning. Returns how many were added.
  int Discover();
  /// Discover()s until every topic of `topics` has a reader matched with a writer, so that nothing
  /// those writers send from now on is missed; returns whether that happened within `timeout`.
  bool WaitForTopics(const std::vector<std::string>& topics, std::chrono::nanoseconds timeout);
  /// Writes what the readers hold into the file; returns how many messages.
  int Poll();
  /// Discover() every `discovery_period` and Poll() every `poll_period`, until `stop()` is true.
  void Run(const std::function<bool()>& stop,
           std::chrono::milliseconds discovery_period = std::chrono::milliseconds(100));
  /// Finishes the file (summary and footer). Idempotent; the destructor calls it.
  void Close();

  /// The topics recorded so far, in the order they were added.
  std::vector<std::string> topics() const;
  const mcap::Statistics& statistics() const;
  std::uint64_t bytes_written() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ambidex::recording
