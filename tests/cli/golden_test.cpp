// Golden command-line tests: each tests/cli/*.yaml names a program and cases of
// {name, args, exit, stdout | stdout_contains, stderr | stderr_contains}. The program's library
// entry point runs in-process (so the sanitizer build checks it), from the source directory.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <functional>
#include <map>
#include <sstream>

#include "nav/cli/nav_bench.hpp"
#include "nav/cli/nav_map.hpp"
#include "nav/cli/nav_render.hpp"
#include "test_support.hpp"

namespace {

using Entry = std::function<int(int, const char* const*, std::ostream&, std::ostream&)>;

const std::map<std::string, Entry>& programs() {
  static const std::map<std::string, Entry> table = {
      {"nav-map", nav::cli::nav_map_main},
      {"nav-render", nav::cli::nav_render_main},
      {"nav-bench", nav::cli::nav_bench_main},
  };
  return table;
}

struct Case {
  std::string file;
  std::string program;
  YAML::Node spec;
  std::string name;
};

std::vector<Case> load_cases() {
  std::vector<Case> out;
  const std::filesystem::path dir = nav::test::source_path("tests/cli");
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    const YAML::Node doc = YAML::LoadFile(f.string());
    for (const YAML::Node& c : doc["cases"]) {
      std::string name = f.stem().string() + "_" + c["name"].as<std::string>();
      for (char& ch : name) {
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      }
      out.push_back({f.filename().string(), doc["program"].as<std::string>(), c, name});
    }
  }
  return out;
}

// Test names in ctest show the case, not a byte dump of the parameter.
void PrintTo(const Case& c, std::ostream* os) { *os << c.file << ": " << c.name; }

class Golden : public ::testing::TestWithParam<Case> {};

TEST_P(Golden, Matches) {
  const Case& c = GetParam();
  std::filesystem::current_path(NAV_SOURCE_DIR);
  std::vector<std::string> args{c.program};
  for (const YAML::Node& a : c.spec["args"]) args.push_back(a.as<std::string>());
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const auto it = programs().find(c.program);
  ASSERT_NE(it, programs().end()) << "unknown program " << c.program << " in " << c.file;
  const int rc = it->second(static_cast<int>(argv.size()), argv.data(), out, err);

  EXPECT_EQ(rc, c.spec["exit"].as<int>()) << "stderr: " << err.str();
  if (c.spec["stdout"]) {
    EXPECT_EQ(out.str(), c.spec["stdout"].as<std::string>());
  }
  if (c.spec["stderr"]) {
    EXPECT_EQ(err.str(), c.spec["stderr"].as<std::string>());
  }
  if (c.spec["stdout_contains"]) {
    EXPECT_NE(out.str().find(c.spec["stdout_contains"].as<std::string>()), std::string::npos)
        << out.str();
  }
  if (c.spec["stderr_contains"]) {
    EXPECT_NE(err.str().find(c.spec["stderr_contains"].as<std::string>()), std::string::npos)
        << err.str();
  }
}

INSTANTIATE_TEST_SUITE_P(Cli, Golden, ::testing::ValuesIn(load_cases()),
                         [](const ::testing::TestParamInfo<Case>& p) { return p.param.name; });

// Every bad fixture must be covered by a golden case, so a new fixture cannot go unchecked.
TEST(GoldenCoverage, EveryBadFixtureHasACase) {
  std::string all;
  for (const Case& c : load_cases()) {
    for (const YAML::Node& a : c.spec["args"]) all += a.as<std::string>() + "\n";
  }
  for (const auto& e :
       std::filesystem::directory_iterator(nav::test::source_path("tests/fixtures/bad"))) {
    const std::string rel = "tests/fixtures/bad/" + e.path().filename().string();
    EXPECT_NE(all.find(rel + "\n"), std::string::npos) << rel << " has no golden case";
  }
}

}  // namespace
