// A plugin compiled with -D_GLIBCXX_USE_CXX11_ABI=0 (the pre-C++11 std::string): every framework
// function it calls with a std::string is mangled differently, so dlopen() would fail on the
// first of them ("undefined symbol"). The loader must report the ABI difference itself, read from
// the file's exported constants, without dlopen: the static initializer writes the file named by
// AMBIDEX_TEST_LOAD_MARKER (when set), which makes a load observable.
#include <string>

#include "framework/runtime/component/component.hpp"
#include "framework/runtime/plugin/register.hpp"
#include "tests/unit/graph/test_plugins/load_marker.hpp"

namespace {
const test_plugins::LoadMarker kLoadMarker("string_abi");
}  // namespace

namespace abi_test {

class Named final : public ambidex::component::Component {
 public:
  static constexpr const char kType[] = "abi_test::Named";
  explicit Named(const ambidex::component::ComponentOptions& options) : Component(options) {
    DeclareParam<std::string>("label", "old", "a string parameter");
  }
};

}  // namespace abi_test

AMBIDEX_REGISTER_PLUGIN(string_abi, abi_test::Named);
