// Serialized messages: the CDR a recording stores decodes back to the sample, foreign or cut bytes
// are refused (never read out of bounds), and every message type has a self-contained IDL schema.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "framework/common/error.hpp"
#include "framework/msgs/cdr.hpp"
#include "framework/msgs/codec.hpp"
#include "framework/msgs/idl_schema.hpp"
#include "framework/msgs/messages.hpp"
#include "tests/support/allocation_counter.hpp"

namespace ambidex::msgs {
namespace {

const MessageCodec& Codec(const char* type) {
  const MessageCodec* c = FindCodec(type);
  EXPECT_NE(c, nullptr) << type;
  return *c;
}

TEST(Cdr, AJointStateRoundTrips) {
  Sample<ambidex_msgs_JointState> js;
  js->header.stamp.sec = 12;
  js->header.stamp.nanosec = 345;
  SetString(js->header.frame_id, "base");
  Assign(js->names, std::vector<std::string>{"hip_yaw", "shoulder_1", "elbow"});
  Assign(js->position, std::vector<double>{0.1, -0.25, 1.5});
  Assign(js->velocity, std::vector<double>{0.0, 0.5, -0.5});
  const auto& codec = Codec("ambidex::msgs::JointState");
  const std::vector<std::uint8_t> cdr = EncodeCdr(codec, &js.get());
  Sample<ambidex_msgs_JointState> back;
  DecodeCdr(codec, cdr, &back.get());
  EXPECT_EQ(codec.ToJson(&back.get()), codec.ToJson(&js.get()));
  EXPECT_EQ(back->position._length, 3u);
  EXPECT_DOUBLE_EQ(back->position._buffer[1], -0.25);
  EXPECT_EQ(View(back->names._buffer[2]), "elbow");
  // @appendable: XCDR2, delimited, little endian (D_CDR2_LE).
  EXPECT_EQ(cdr[0], 0x00);
  EXPECT_EQ(cdr[1], 0x09);
}

// What a replay does per message: decoding into one reused sample with a reused buffer does not
// allocate once both have grown.
TEST(Cdr, DecodingIntoAReusedSampleDoesNotAllocate) {
  Sample<ambidex_msgs_JointState> js;
  Assign(js->names, std::vector<std::string>{"a", "b", "c"});
  Assign(js->position, std::vector<double>{1.0, 2.0, 3.0});
  const auto& codec = Codec("ambidex::msgs::JointState");
  const std::vector<std::uint8_t> cdr = EncodeCdr(codec, &js.get());
  Sample<ambidex_msgs_JointState> out;
  std::vector<std::uint64_t> scratch;
  DecodeCdr(codec, cdr, &out.get(), scratch);
  const long before = test_support::AllocationCount();
  for (int i = 0; i < 100; ++i)
    DecodeCdr(codec, cdr, &out.get(), scratch);
  EXPECT_EQ(test_support::AllocationCount() - before, 0);
  EXPECT_DOUBLE_EQ(out->position._buffer[2], 3.0);
}

TEST(Cdr, EveryCutOfAMessageIsRefused) {
  Sample<ambidex_msgs_JointState> js;
  Assign(js->names, std::vector<std::string>{"a", "bb"});
  Assign(js->position, std::vector<double>{1.0, 2.0});
  const auto& codec = Codec("ambidex::msgs::JointState");
  const std::vector<std::uint8_t> cdr = EncodeCdr(codec, &js.get());
  for (std::size_t n = 0; n < cdr.size(); ++n) {
    void* sample = AllocSample(codec);
    EXPECT_THROW(DecodeCdr(codec, std::span(cdr.data(), n), sample), InputError) << n;
    FreeSample(codec, sample);
  }
}

TEST(Cdr, AForeignEncapsulationOrAnOversizedSequenceIsRefused) {
  Sample<ambidex_msgs_JointState> js;
  Assign(js->position, std::vector<double>{1.0});
  const auto& codec = Codec("ambidex::msgs::JointState");
  std::vector<std::uint8_t> cdr = EncodeCdr(codec, &js.get());
  Sample<ambidex_msgs_JointState> out;
  auto bad = cdr;
  bad[1] = 0x42;  // no such encapsulation
  try {
    DecodeCdr(codec, bad, &out.get());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("encapsulation"), std::string::npos) << e.what();
  }
  // The DHEADER (the byte count of the struct) says more than there is.
  bad = cdr;
  bad[4] = 0xff;
  bad[5] = 0xff;
  EXPECT_THROW(DecodeCdr(codec, bad, &out.get()), InputError);
}

// A struct whose DHEADER leaves members out (an older version of the type): Cyclone fills in the
// defaults it can (sequences, strings, @final structs) and this build refuses the rest (an
// @appendable member such as a Scene's target, whose default Cyclone 0.10.2 aborts on).
TEST(Cdr, AStructThatLeavesMembersOutDecodesToDefaultsOrIsRefused) {
  Sample<ambidex_msgs_JointState> js;
  Assign(js->position, std::vector<double>{1.0, 2.0});
  const auto& js_codec = Codec("ambidex::msgs::JointState");
  std::vector<std::uint8_t> cdr = EncodeCdr(js_codec, &js.get());
  std::fill(cdr.begin() + 4, cdr.begin() + 8, 0);  // DHEADER 0: every member left out
  Sample<ambidex_msgs_JointState> back;
  DecodeCdr(js_codec, cdr, &back.get());
  EXPECT_EQ(back->position._length, 0u);
  EXPECT_EQ(View(back->header.frame_id), "");

  Sample<ambidex_msgs_Scene> scene;
  SetString(scene->target.name, "cup");
  const auto& scene_codec = Codec("ambidex::msgs::Scene");
  cdr = EncodeCdr(scene_codec, &scene.get());
  std::fill(cdr.begin() + 4, cdr.begin() + 8, 0);
  Sample<ambidex_msgs_Scene> out;
  try {
    DecodeCdr(scene_codec, cdr, &out.get());
    FAIL() << "decoded a scene without its target";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lacks members"), std::string::npos) << e.what();
  }
}

TEST(IdlSchema, EveryMessageTypeHasASelfContainedSchema) {
  for (const auto& codec : AllCodecs()) {
    const std::string idl = IdlSchema(codec.type_name);
    const std::string name =
        std::string(codec.type_name).substr(std::string("ambidex::msgs::").size());
    EXPECT_NE(idl.find("struct " + name), std::string::npos) << codec.type_name;
    EXPECT_EQ(idl.find("#include"), std::string::npos) << codec.type_name;
    EXPECT_EQ(idl.find("#ifndef"), std::string::npos) << codec.type_name;
    // What it uses is declared before it: the Header of every stamped message.
    if (idl.find(" Header header;") != std::string::npos) {
      EXPECT_LT(idl.find("struct Header"), idl.find("struct " + name + " ")) << codec.type_name;
    }
  }
  EXPECT_EQ(IdlSchema("ambidex::msgs::NoSuchType"), "");
}

}  // namespace
}  // namespace ambidex::msgs
