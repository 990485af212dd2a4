// References a C++ function that no library defines, so dlopen(RTLD_NOW) fails.
#include "framework/runtime/component/component.hpp"
#include "framework/runtime/plugin/register.hpp"

namespace broken {
double MissingHelper(const std::string& what, int count);  // declared, never defined

class UsesMissing final : public ambidex::component::Component {
 public:
  static constexpr const char kType[] = "test::UsesMissing";
  explicit UsesMissing(const ambidex::component::ComponentOptions& options) : Component(options) {
    DeclareParam<double>("gain", MissingHelper(options.name, 3), "needs the missing helper");
  }
};
}  // namespace broken

AMBIDEX_REGISTER_PLUGIN(undefined_symbol, broken::UsesMissing);
