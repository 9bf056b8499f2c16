// `grainbridge numbers` through the executable: the JSON parses and holds the paper's values.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

namespace {

struct Output {
  std::string text;
  int status = -1;
};

Output run_numbers(const std::string& arguments) {
  const std::string command = std::string(GRAINBRIDGE_BINARY) + " numbers " + arguments + " 2>&1";
  Output out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe)) out.text += buffer.data();
  const int status = pclose(pipe);
  out.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

}  // namespace

TEST(NumbersCommand, ReproducesThePapersWeberNumberAt15RpmAndStrongCohesion) {
  const auto out = run_numbers("--rpm 15 --surface-tension 0.146");
  ASSERT_EQ(out.status, 0) << out.text;
  const auto json = nlohmann::json::parse(out.text);
  EXPECT_GT(json.at("We_paper").get<double>(), 35.0);
  EXPECT_LT(json.at("We_paper").get<double>(), 36.5);
  EXPECT_NEAR(json.at("We").get<double>(), 0.395, 1e-3);
  EXPECT_NEAR(json.at("Bo").get<double>(), 5.931, 1e-3);
  EXPECT_NEAR(json.at("Fr").get<double>(), 0.156, 1e-3);
  EXPECT_NEAR(json.at("C_E").get<double>(), 4.31, 1e-2);
  EXPECT_NEAR(json.at("inputs").at("drum_radius").get<double>(), 96 * 1.01e-3, 1e-12);
}

// Reference values: C_E and We_paper across gamma and rpm.
TEST(NumbersCommand, MatchesTheReferenceTableOfThePapersCases) {
  struct Case {
    double gamma, rpm, C_E, We_paper;
  };
  const Case cases[] = {{0.146, 25, 5.56, 100},
                        {0.073, 20, 4.22, 128},
                        {0.0365, 25, 4.34, 400},
                        {0.0183, 15, 2.74, 287},
                        {0.0, 20, 2.50, NAN}};
  for (const auto& c : cases) {
    const auto out =
        run_numbers("--rpm " + std::to_string(c.rpm) + " --surface-tension " + std::to_string(c.gamma));
    ASSERT_EQ(out.status, 0) << out.text;
    const auto json = nlohmann::json::parse(out.text);
    EXPECT_NEAR(json.at("C_E").get<double>(), c.C_E, 0.01) << c.gamma << " N/m, " << c.rpm << " rpm";
    if (std::isnan(c.We_paper))
      EXPECT_TRUE(json.at("We_paper").is_null());  // dry: We is infinite
    else
      EXPECT_NEAR(json.at("We_paper").get<double>(), c.We_paper, 0.01 * c.We_paper);
  }
}

TEST(NumbersCommand, LambdaAndDrumOptionsChangeTheResult) {
  const auto json =
      nlohmann::json::parse(run_numbers("--rpm 15 --surface-tension 0 --lambda 10 --radius 0.2").text);
  const double fr = std::sqrt(std::pow(15 * 2 * M_PI / 60, 2) * 0.2 / 9.81);
  EXPECT_NEAR(json.at("Fr").get<double>(), fr, 1e-12);
  EXPECT_NEAR(json.at("C_E").get<double>(), 10 * fr, 1e-12);
}

TEST(NumbersCommand, RejectsANegativeSurfaceTensionAndAMissingRate) {
  EXPECT_EQ(run_numbers("--rpm 15 --surface-tension -1").status, 2);
  EXPECT_EQ(run_numbers("--surface-tension 0.1").status, 2);
}

// 1e300 rpm printed Fr, We and C_E as null with exit 0. The limit is the scenes' drum speed,
// omega^2 R / g <= 10: 303.7 rpm in the paper's drum (R = 96 r_p = 0.09696 m).
TEST(NumbersCommand, ASpeedBeyondTheScenesLimitIsRefused) {
  EXPECT_EQ(run_numbers("--rpm 300 --surface-tension 0.073").status, 0);
  for (const char* rpm : {"310", "1e300"}) {
    const auto out = run_numbers(std::string("--rpm ") + rpm + " --surface-tension 0.073");
    EXPECT_EQ(out.status, 2) << out.text;
    EXPECT_NE(out.text.find("--rpm: expected at most 303.7"), std::string::npos) << out.text;
    EXPECT_NE(out.text.find(std::string("got ") + (rpm[1] == 'e' ? "1e+300" : rpm)), std::string::npos)
        << out.text;
  }
}

// Finite options whose groups overflow printed them as null with exit 0.
TEST(NumbersCommand, GroupsThatOverflowAreRefusedNamingTheOptions) {
  const auto out = run_numbers("--rpm 15 --surface-tension 1e308");
  EXPECT_EQ(out.status, 2) << out.text;
  EXPECT_NE(out.text.find("Bo, C_E overflow for --rpm 15 --surface-tension 1e+308"), std::string::npos)
      << out.text;
  const auto weber = run_numbers("--rpm 15 --surface-tension 1e-320");
  EXPECT_EQ(weber.status, 2) << weber.text;
  EXPECT_NE(weber.text.find("We, We_paper overflow"), std::string::npos) << weber.text;
}
