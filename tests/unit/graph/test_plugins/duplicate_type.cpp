// Provides test::Source, which good_plugin provides too.
#include "framework/runtime/component/component.hpp"
#include "framework/runtime/plugin/register.hpp"

namespace other {
class Source final : public ambidex::component::Component {
 public:
  static constexpr const char kType[] = "test::Source";
  explicit Source(const ambidex::component::ComponentOptions& options) : Component(options) {}
};
}  // namespace other

AMBIDEX_REGISTER_PLUGIN(duplicate_type, other::Source);
