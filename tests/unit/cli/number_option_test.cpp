// How the command line declares numeric options (tools/ambidex/number_option.hpp): strict
// parsing, finite values, ranges, and the CLI11 option that refuses the rest naming itself.
#include <gtest/gtest.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tools/ambidex/number_option.hpp"

namespace ambidex::tools {
namespace {

// The reason ParseNumber gives for `text` ("" when it parses).
template <class T>
std::string Why(const char* text, const NumberRange<T>& range) {
  std::string why;
  const std::optional<T> v = ParseNumber(text, range, why);
  EXPECT_EQ(v.has_value(), why.empty()) << text;
  return why;
}

TEST(NumberOption, IntegersAreWholeDecimalAndInRange) {
  const NumberRange<int> domains = InRange(0, 230);
  std::string why;
  EXPECT_EQ(ParseNumber("230", domains, why), std::optional<int>(230));
  EXPECT_EQ(ParseNumber("010", domains, why), std::optional<int>(10));  // decimal, not octal
  EXPECT_EQ(Why("231", domains), "231 is outside [0, 230]");
  EXPECT_EQ(Why("-1", domains), "-1 is outside [0, 230]");
  EXPECT_EQ(Why("99999999999999999999", domains), "99999999999999999999 is outside [0, 230]");
  EXPECT_EQ(Why("1.5", domains), "'1.5' is not an integer");
  EXPECT_EQ(Why("0x10", domains), "'0x10' is not an integer");
  EXPECT_EQ(Why(" 1", domains), "' 1' is not an integer");
  EXPECT_EQ(Why("", domains), "'' is not an integer");
  // An int outside int's range is out of range, not wrapped.
  EXPECT_EQ(Why("4294967296", NumberRange<int>{}),
            "4294967296 is outside [-2147483648, 2147483647]");
}

TEST(NumberOption, AnUnsignedNeverTakesANegative) {
  std::string why;
  EXPECT_EQ(ParseNumber("18446744073709551615", kSeeds, why),
            std::optional<std::uint64_t>(UINT64_MAX));
  EXPECT_EQ(Why("-1", kSeeds), "-1 is outside [0, 18446744073709551615]");
  EXPECT_EQ(Why("-0", kSeeds), "-0 is outside [0, 18446744073709551615]");
  EXPECT_EQ(Why("18446744073709551616", kSeeds),
            "18446744073709551616 is outside [0, 18446744073709551615]");
  EXPECT_EQ(Why("-x", kSeeds), "'-x' is not an integer");
}

TEST(NumberOption, FloatingPointIsFiniteAndInRange) {
  std::string why;
  EXPECT_EQ(ParseNumber("1.5e3", kSeconds, why), std::optional<double>(1500.0));
  EXPECT_EQ(ParseNumber("1e6", kSeconds, why), std::optional<double>(1e6));
  for (const char* text : {"nan", "NaN", "-nan", "inf", "-inf", "infinity"})
    EXPECT_EQ(Why(text, kSeconds), fmt::format("'{}' is not a finite number", text));
  EXPECT_EQ(Why("0", kSeconds), "0 is outside (0, 1000000]");
  EXPECT_EQ(Why("-1", kSeconds), "-1 is outside (0, 1000000]");
  EXPECT_EQ(Why("1000001", kSeconds), "1000001 is outside (0, 1000000]");
  EXPECT_EQ(Why("1e999", kSeconds), "1e999 is outside (0, 1000000]");
  EXPECT_EQ(Why("5s", kSeconds), "'5s' is not a number");
  EXPECT_EQ(Why("0x1p3", kSeconds), "'0x1p3' is not a number");
}

TEST(NumberOption, TheOptionRefusesNamingItselfAndShowsItsRange) {
  CLI::App app;
  double seconds = 0;
  int domain = -1;
  AddNumber(app, "--duration", seconds, "stop after S seconds", kSeconds);
  AddNumber(app, "--domain", domain, "DDS domain", InRange(0, 230));
  const auto parse = [&](std::vector<std::string> args) {
    std::reverse(args.begin(), args.end());  // CLI11 takes them back to front
    try {
      app.parse(args);
    } catch (const CLI::ParseError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(parse({"--duration", "nan"}), "--duration: 'nan' is not a finite number");
  EXPECT_EQ(parse({"--domain", "-1"}), "--domain: -1 is outside [0, 230]");
  EXPECT_EQ(parse({"--duration", "2.5", "--domain", "010"}), "");
  EXPECT_EQ(seconds, 2.5);
  EXPECT_EQ(domain, 10);  // what was validated is what is stored
  const std::string help = app.help();
  EXPECT_NE(help.find("--duration FLOAT:(0, 1000000]"), std::string::npos) << help;
  EXPECT_NE(help.find("--domain INT:[0, 230]"), std::string::npos) << help;
}

}  // namespace
}  // namespace ambidex::tools
