// Fuzz target: recordings (recording::LoadRecording: the MCAP reader, then each message's CDR
// checked and decoded), behind `ambidex replay`, `log echo|compare` and recording::Playback. A
// recording may come from anywhere. Contract: messages that each decode to their channel's type
// and print as JSON (`log echo`); or an InputError that names the file.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "framework/recording/recorded_messages.hpp"
#include "tests/fuzz/fuzz_contract.hpp"

namespace {

/// The file each input is written to: LoadRecording reads a path, as the commands do.
const std::string& InputPath() {
  static const std::string path =
      (std::filesystem::temp_directory_path() /
       ("ambidex_fuzz_recording_" + std::to_string(::getpid()) + ".mcap"))
          .string();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ambidex;
  const std::string& path = InputPath();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  fuzz::Expect(
      [&] {
        const recording::RecordedMessages recording =
            recording::LoadRecording(path, [](const std::string&) { return true; });
        for (const auto& message : recording.messages) {
          fuzz::Require(message.channel < recording.channels.size(),
                        "a message of a channel that does not exist");
          // What `ambidex log echo` prints of it must be JSON.
          recording::RecordedChannel& channel = *recording.channels[message.channel];
          const std::string json = channel.codec->ToJson(channel.Decode(message.cdr));
          fuzz::Require(nlohmann::json::accept(json), "a message whose JSON does not parse", json);
        }
      },
      [&](std::string_view message) {
        fuzz::Require(message.find(path) != std::string_view::npos,
                      "a recording error that does not name the file", message);
      });
  std::remove(path.c_str());
  return 0;
}
