// The lifecycle walk configure -> activate -> deactivate -> cleanup -> shutdown, with the failure
// paths (kFailure stays, kError / exceptions enter the error state) and invalid transitions.
#include <gtest/gtest.h>

#include "framework/runtime/executor/runtime.hpp"
#include "tests/unit/framework/probe_component.hpp"

namespace ambidex::test {
namespace {

using component::LifecycleError;
using component::Runtime;
using component::State;

class ComponentLifecycle : public ::testing::Test {
 protected:
  transport::DomainLease lease_ = transport::DomainLease::Acquire();
  Runtime runtime_{{.domain_id = lease_.id(), .process_name = "lifecycle_test"}};

  Probe& Add(const std::string& name) {
    return static_cast<Probe&>(
        runtime_.AddComponent(std::make_unique<Probe>(Options(name, &runtime_))));
  }
};

TEST_F(ComponentLifecycle, FullWalkVisitsEveryStateOnce) {
  Probe& p = Add("p");
  EXPECT_EQ(p.state(), State::kUnconfigured);
  EXPECT_TRUE(p.Configure());
  EXPECT_EQ(p.state(), State::kInactive);
  EXPECT_TRUE(p.Activate());
  EXPECT_EQ(p.state(), State::kActive);
  EXPECT_TRUE(p.Deactivate());
  EXPECT_EQ(p.state(), State::kInactive);
  EXPECT_TRUE(p.Cleanup());
  EXPECT_EQ(p.state(), State::kUnconfigured);
  EXPECT_TRUE(p.Configure());  // a cleaned-up component can be configured again
  EXPECT_TRUE(p.Shutdown());
  EXPECT_EQ(p.state(), State::kFinalized);
  EXPECT_EQ(p.configured, 2);
  EXPECT_EQ(p.activated, 1);
  EXPECT_EQ(p.deactivated, 1);
  EXPECT_EQ(p.cleaned, 1);
  EXPECT_EQ(p.shut, 1);
  EXPECT_EQ(p.errors, 0);
  EXPECT_TRUE(p.Shutdown());  // idempotent
  EXPECT_EQ(p.shut, 1);
}

TEST_F(ComponentLifecycle, FailureStaysInTheCurrentState) {
  Probe& p = Add("p");
  p.configure_result = CallbackReturn::kFailure;
  EXPECT_FALSE(p.Configure());
  EXPECT_EQ(p.state(), State::kUnconfigured);
  p.configure_result = CallbackReturn::kSuccess;
  ASSERT_TRUE(p.Configure());
  p.activate_result = CallbackReturn::kFailure;
  EXPECT_FALSE(p.Activate());
  EXPECT_EQ(p.state(), State::kInactive);
  p.activate_result = CallbackReturn::kSuccess;
  ASSERT_TRUE(p.Activate());
  p.deactivate_result = CallbackReturn::kFailure;
  EXPECT_FALSE(p.Deactivate());
  EXPECT_EQ(p.state(), State::kActive);
  p.deactivate_result = CallbackReturn::kSuccess;
  ASSERT_TRUE(p.Deactivate());
  p.cleanup_result = CallbackReturn::kFailure;
  EXPECT_FALSE(p.Cleanup());
  EXPECT_EQ(p.state(), State::kInactive);
  EXPECT_EQ(p.errors, 0);
}

TEST_F(ComponentLifecycle, ErrorResultEntersErrorStateWithMessage) {
  Probe& p = Add("p");
  ASSERT_TRUE(p.Configure());
  p.activate_result = CallbackReturn::kError;
  EXPECT_FALSE(p.Activate());
  EXPECT_EQ(p.state(), State::kError);
  EXPECT_EQ(p.errors, 1);
  EXPECT_NE(p.error_message().find("on_activate returned an error"), std::string::npos);
  EXPECT_THROW(p.Activate(), LifecycleError);
  // Cleanup recovers from the error state.
  EXPECT_TRUE(p.Cleanup());
  EXPECT_EQ(p.state(), State::kUnconfigured);
  EXPECT_EQ(p.error_message(), "");
}

TEST_F(ComponentLifecycle, ExceptionEntersErrorStateWithItsText) {
  Probe& p = Add("p");
  ASSERT_TRUE(p.Configure());
  p.throw_in_activate = true;
  EXPECT_FALSE(p.Activate());
  EXPECT_EQ(p.state(), State::kError);
  EXPECT_NE(p.last_error.find("boom in activate"), std::string::npos) << p.last_error;
}

TEST_F(ComponentLifecycle, OnErrorSuccessRecoversToUnconfigured) {
  Probe& p = Add("p");
  p.error_result = CallbackReturn::kSuccess;
  p.configure_result = CallbackReturn::kError;
  EXPECT_FALSE(p.Configure());
  EXPECT_EQ(p.errors, 1);
  EXPECT_EQ(p.state(), State::kUnconfigured);
}

TEST_F(ComponentLifecycle, InvalidTransitionsThrow) {
  Probe& p = Add("p");
  EXPECT_THROW(p.Activate(), LifecycleError);
  EXPECT_THROW(p.Deactivate(), LifecycleError);
  EXPECT_THROW(p.Cleanup(), LifecycleError);
  ASSERT_TRUE(p.Configure());
  EXPECT_THROW(p.Configure(), LifecycleError);
  EXPECT_THROW(p.Deactivate(), LifecycleError);
  ASSERT_TRUE(p.Shutdown());
  EXPECT_THROW(p.Configure(), LifecycleError);
}

TEST(ComponentLifecycleNoRuntime, ConfigureWithoutRuntimeThrows) {
  Probe p(Options("alone"));
  EXPECT_THROW(p.Configure(), LifecycleError);
  EXPECT_EQ(p.state(), State::kUnconfigured);
}

TEST_F(ComponentLifecycle, RuntimeDrivesAllAndOneFailureDoesNotStopTheOthers) {
  Probe& a = Add("a");
  Probe& b = Add("b");
  Probe& c = Add("c");
  b.configure_result = CallbackReturn::kError;
  EXPECT_FALSE(runtime_.ConfigureAll());
  EXPECT_EQ(a.state(), State::kInactive);
  EXPECT_EQ(b.state(), State::kError);
  EXPECT_EQ(c.state(), State::kInactive);
  EXPECT_TRUE(runtime_.ActivateAll());
  EXPECT_EQ(a.state(), State::kActive);
  EXPECT_EQ(c.state(), State::kActive);
  EXPECT_TRUE(runtime_.DeactivateAll());
  EXPECT_TRUE(runtime_.CleanupAll());
  EXPECT_EQ(a.state(), State::kUnconfigured);
  runtime_.ShutdownAll();
  EXPECT_EQ(a.state(), State::kFinalized);
  EXPECT_EQ(b.state(), State::kFinalized);
  EXPECT_EQ(b.shut, 0);  // on_shutdown is not called on a component in the error state
  EXPECT_EQ(c.shut, 1);
}

TEST_F(ComponentLifecycle, DuplicateComponentNameIsRejected) {
  Add("same");
  EXPECT_THROW(Add("same"), InputError);
  EXPECT_EQ(runtime_.components().size(), 1u);
  EXPECT_NE(runtime_.Find("same"), nullptr);
  EXPECT_EQ(runtime_.Find("other"), nullptr);
}

}  // namespace
}  // namespace ambidex::test
