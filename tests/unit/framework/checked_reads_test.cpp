// Checked reads: a reader of a type that Cyclone 0.10.2's own reader can abort on drops a sample
// it cannot read (a struct cut short by another participant) and goes on with the next one, and
// the types are classified consistently with what the decoder refuses.
#include <gtest/gtest.h>

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <algorithm>
#include <string>
#include <thread>
#include <vector>

#include "framework/common/error.hpp"
#include "framework/msgs/cdr.hpp"
#include "framework/msgs/codec.hpp"
#include "framework/msgs/messages.hpp"
#include "framework/runtime/transport/cdr_stream.hpp"
#include "framework/runtime/transport/publisher.hpp"
#include "framework/runtime/transport/subscriber.hpp"

namespace ambidex::transport {
namespace {

using namespace std::chrono_literals;
using component::Qos;

/// Every type whose all-members-cut sample the decoder refuses as unreadable by Cyclone is one
/// that readers check; the joint states, which the control loop reads at 1 kHz, are not.
TEST(CheckedReads, TheTypesCycloneCanAbortOnAreCheckedAndTheJointStatesAreNot) {
  int checked = 0;
  for (const msgs::MessageCodec& codec : msgs::AllCodecs()) {
    SCOPED_TRACE(codec.type_name);
    void* sample = msgs::AllocSample(codec);
    std::vector<std::uint8_t> cdr = msgs::EncodeCdr(codec, sample);
    msgs::FreeSample(codec, sample);
    const bool needs = NeedsCheckedReads(*codec.descriptor);
    checked += needs ? 1 : 0;
    if (cdr[1] != 0x09) {  // not an appendable XCDR2 type: nothing can be left out
      EXPECT_FALSE(needs);
      continue;
    }
    std::fill(cdr.begin() + 4, cdr.begin() + 8, 0);  // DHEADER 0: every member left out
    void* out = msgs::AllocSample(codec);
    bool refused = false;
    try {
      msgs::DecodeCdr(codec, cdr, out);
    } catch (const InputError&) {
      refused = true;
    }
    msgs::FreeSample(codec, out);
    if (refused) {
      EXPECT_TRUE(needs);
    }
  }
  EXPECT_TRUE(NeedsCheckedReads(*MessageTraits<ambidex_msgs_Scene>::Descriptor()));
  EXPECT_TRUE(NeedsCheckedReads(*MessageTraits<ambidex_msgs_ObjectList>::Descriptor()));
  EXPECT_FALSE(NeedsCheckedReads(*MessageTraits<ambidex_msgs_JointState>::Descriptor()));
  EXPECT_FALSE(NeedsCheckedReads(*MessageTraits<ambidex_msgs_JointVelocityCommand>::Descriptor()));
  EXPECT_GT(checked, 0);
}

/// Takes one serialized sample from `reader` (a reader of the topic used only for this).
ddsi_serdata* TakeOneSerialized(const ReaderBase& reader) {
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < deadline) {
    ddsi_serdata* sample = nullptr;
    dds_sample_info_t info;
    if (dds_takecdr(reader.handle(), &sample, 1, &info, DDS_ANY_STATE) == 1) return sample;
    std::this_thread::sleep_for(1ms);
  }
  return nullptr;
}

/// A scene whose DHEADER says it holds no member: valid for Cyclone's validation, and its own
/// reader aborts on it (it cannot build the default of the target, an appendable struct). Sent
/// by a rogue participant, it is dropped and counted; the scenes before and after it arrive.
TEST(CheckedReads, ASceneCycloneCannotReadIsDroppedAndTheReaderGoesOn) {
  const DomainLease lease = DomainLease::Acquire();
  Participant participant(lease.id());
  const std::string topic = "/perception/scene";
  Publisher<ambidex_msgs_Scene> pub(participant, topic, Qos::Reliable());
  Subscriber<ambidex_msgs_Scene> reader(participant, topic, Qos::Reliable());
  Subscriber<ambidex_msgs_Scene> probe(participant, topic, Qos::Reliable());
  ASSERT_TRUE(pub.WaitForReaders(2, 10s));

  msgs::Sample<ambidex_msgs_Scene> scene;
  msgs::SetString(scene->target.name, "cup");
  pub.Publish(*scene);
  // The same scene as it went over the wire, cut to no member, written as raw CDR.
  ddsi_serdata* good = TakeOneSerialized(probe);
  ASSERT_NE(good, nullptr);
  std::vector<std::uint8_t> bytes(ddsi_serdata_size(good));
  ddsi_serdata_to_ser(good, 0, bytes.size(), bytes.data());
  std::fill(bytes.begin() + 4, bytes.begin() + 8, 0);
  ddsrt_iovec_t iov{bytes.data(), static_cast<ddsrt_iov_len_t>(bytes.size())};
  ddsi_serdata* cut = ddsi_serdata_from_ser_iov(good->type, SDK_DATA, 1, &iov, bytes.size());
  ddsi_serdata_unref(good);
  ASSERT_NE(cut, nullptr) << "Cyclone's validation refused the cut scene";
  ASSERT_EQ(dds_writecdr(pub.handle(), cut), DDS_RETCODE_OK);
  msgs::SetString(scene->target.name, "plate");
  pub.Publish(*scene);

  std::vector<std::string> targets;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (targets.size() < 2 && std::chrono::steady_clock::now() < deadline) {
    reader.Take(
        [&](const ambidex_msgs_Scene& s) { targets.emplace_back(msgs::View(s.target.name)); });
    std::this_thread::sleep_for(1ms);
  }
  EXPECT_EQ(targets, (std::vector<std::string>{"cup", "plate"}));
  EXPECT_EQ(reader.dropped_samples(), 1u);
}

}  // namespace
}  // namespace ambidex::transport
