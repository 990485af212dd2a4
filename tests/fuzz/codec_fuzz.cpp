// Fuzz target: the message codecs behind `ambidex topic pub|echo` (msgs::MessageCodec). The
// first byte chooses the message type; the rest is the YAML or JSON text of a sample. Contract:
// the text fills a sample whose JSON parses and reads back to the same JSON (what `topic echo`
// prints, `topic pub` accepts); or an InputError that says what is wrong.
#include <nlohmann/json.hpp>

#include "framework/msgs/codec.hpp"
#include "tests/fuzz/fuzz_contract.hpp"

namespace {

using ambidex::msgs::MessageCodec;

/// A zeroed sample of one type, freed with its contents.
class Sample {
 public:
  explicit Sample(const MessageCodec& codec)
      : codec_(codec), sample_(ambidex::msgs::AllocSample(codec)) {}
  ~Sample() { ambidex::msgs::FreeSample(codec_, sample_); }
  Sample(const Sample&) = delete;
  Sample& operator=(const Sample&) = delete;
  void* get() const { return sample_; }

 private:
  const MessageCodec& codec_;
  void* sample_;
};

void CheckRoundTrip(const MessageCodec& codec, const Sample& sample) {
  using ambidex::fuzz::Require;
  const std::string json = codec.ToJson(sample.get());
  Require(nlohmann::json::accept(json), "to_json printed text that is not JSON", json);
  Sample again(codec);
  const bool read = ambidex::fuzz::Expect([&] { codec.FromYaml(json, again.get()); },
                                          [&](std::string_view message) {
                                            ambidex::fuzz::Violation(
                                                "to_json's text does not read back", message);
                                          });
  if (read)
    Require(codec.ToJson(again.get()) == json, "a JSON round trip changed the sample", json);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ambidex;
  if (size == 0) return 0;
  const auto& codecs = msgs::AllCodecs();
  const MessageCodec& codec = codecs[data[0] % codecs.size()];
  const std::string text(fuzz::AsText(data + 1, size - 1));
  Sample sample(codec);
  const bool filled = fuzz::Expect(
      [&] { codec.FromYaml(text, sample.get()); },
      [](std::string_view message) { fuzz::Require(!message.empty(), "an empty error message"); });
  if (filled) CheckRoundTrip(codec, sample);
  return 0;
}
