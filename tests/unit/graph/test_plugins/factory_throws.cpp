// A component whose constructor throws: the loader reports "factory threw" with the message.
#include <stdexcept>

#include "framework/runtime/component/component.hpp"
#include "framework/runtime/plugin/register.hpp"

namespace broken {
class Throws final : public ambidex::component::Component {
 public:
  static constexpr const char kType[] = "test::Throws";
  explicit Throws(const ambidex::component::ComponentOptions& options) : Component(options) {
    throw std::runtime_error("the calibration table is missing");
  }
};
}  // namespace broken

AMBIDEX_REGISTER_PLUGIN(factory_throws, broken::Throws);
