#pragma once
/// @file
/// The DDS domain of the commands that join one (run, launch, topic, demo): `--domain D`, else
/// $AMBIDEX_DOMAIN_ID, else 0. Both must be a domain id of transport::Participant, [0, 230]: a
/// bad `--domain` fails the parse, a bad $AMBIDEX_DOMAIN_ID is an InputError naming it (exit 2).
#include <cstdint>
#include <cstdlib>
#include <string>

#include "framework/common/error.hpp"
#include "framework/runtime/transport/participant.hpp"
#include "tools/ambidex/number_option.hpp"

namespace ambidex::tools {

/// The DDS domain ids Ambidex joins.
inline constexpr NumberRange<int> kDomainIds =
    InRange(0, static_cast<int>(transport::kMaxDomainId));

/// Adds `--domain D` bound to `domain`; `domain` keeps its value (-1: not given) when absent.
inline CLI::Option* AddDomainOption(CLI::App& cmd, int& domain, const std::string& help) {
  return AddNumber(cmd, "--domain", domain, help, kDomainIds);
}

/// The domain to join: `option` when given (>= 0), else $AMBIDEX_DOMAIN_ID, else 0.
/// @throws InputError when $AMBIDEX_DOMAIN_ID is set but not a domain id.
inline std::uint32_t DomainId(int option) {
  if (option >= 0) return static_cast<std::uint32_t>(option);
  const char* env = std::getenv("AMBIDEX_DOMAIN_ID");
  if (env == nullptr) return 0;
  std::string why;
  const std::optional<int> id = ParseNumber(env, kDomainIds, why);
  if (!id) throw InputError("$AMBIDEX_DOMAIN_ID: " + why);
  return static_cast<std::uint32_t>(*id);
}

}  // namespace ambidex::tools
