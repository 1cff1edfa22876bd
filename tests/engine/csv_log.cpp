// The CSV log reads back to the same doubles it wrote (docs/engine.md: a log loses nothing).
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <unistd.h>
#include <vector>

#include "engine/csv_log.hpp"
#include "engine/errors.hpp"

using namespace aidrive;

TEST_CASE("a CSV log reads back every double it wrote, subnormal ones included", "[engine][log]") {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("aidrive_csv_roundtrip_" + std::to_string(getpid()) + ".csv"))
                               .string();
  // A decaying state passes through subnormal values (a thesis run logged -1.339e-308).
  const std::vector<double> values = {-1.3390267075607705e-308,
                                      std::numeric_limits<double>::denorm_min(),
                                      std::numeric_limits<double>::min(),
                                      std::numeric_limits<double>::max(),
                                      0.1,
                                      -0.0};
  {
    CsvLog log(path);
    log.header({"a", "b", "c", "d", "e", "f"});
    log.row(0.5, values);
  }
  const MemoryLog back = read_csv_log(path);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::string name = std::string(1, static_cast<char>('a' + i));
    CAPTURE(name);
    CHECK(back.column(name).at(0) == values[i]);
  }
  std::filesystem::remove(path);
}

TEST_CASE("a CSV log writes every number as fmt's shortest round-trip text, the longest too",
          "[engine][log]") {
  // The text of a log is part of its record (a rerun compares logs byte for byte):
  // any faster formatting must write exactly what fmt's "{}" writes, e.g. 100000
  // and not 1e+05 (std::to_chars' shortest), and have room for 24 characters.
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("aidrive_csv_text_" + std::to_string(getpid()) + ".csv"))
                               .string();
  std::vector<double> values = {100000.0, 1e16, 1e-5, 1e-4, 123456789012345680.0, -0.0, 3.0,
                                -2.2250738585072014e-308, -1.7976931348623157e308,
                                std::numeric_limits<double>::quiet_NaN(),
                                std::numeric_limits<double>::infinity(),
                                -std::numeric_limits<double>::infinity()};
  std::mt19937_64 bits(20261215);
  for (int i = 0; i < 2000; ++i) {  // arbitrary bit patterns: every exponent, some NaNs
    const std::uint64_t b = bits();
    double v;
    std::memcpy(&v, &b, sizeof v);
    values.push_back(v);
  }
  std::string expected = fmt::format("{}", 0.25);
  for (double v : values) expected += fmt::format(",{}", v);
  {
    CsvLog log(path);
    log.row(0.25, values);
  }
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  CHECK(text.str() == expected + "\n");
  std::filesystem::remove(path);
}

TEST_CASE("a CSV log with a number out of double range or not a number is bad input",
          "[engine][log]") {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("aidrive_csv_bad_" + std::to_string(getpid()) + ".csv"))
                               .string();
  for (const char* cell : {"1e999", "x"}) {
    {
      std::FILE* f = std::fopen(path.c_str(), "w");
      REQUIRE(f);
      std::fprintf(f, "t,a\n0,%s\n", cell);
      std::fclose(f);
    }
    CAPTURE(cell);
    CHECK_THROWS_AS(read_csv_log(path), InputError);
  }
  std::filesystem::remove(path);
}

TEST_CASE("a CSV field with a comma, quote or newline is quoted as RFC 4180 says", "[engine][log]") {
  CHECK(csv_field("plain [rad/s]") == "plain [rad/s]");
  CHECK(csv_field("a, b") == "\"a, b\"");
  CHECK(csv_field("say \"hi\"") == "\"say \"\"hi\"\"\"");
  CHECK(csv_field("two\nlines") == "\"two\nlines\"");
  CHECK(csv_field("cr\r") == "\"cr\r\"");
  CHECK(csv_field("") == "");
}

TEST_CASE("CSV rows read back quoted fields with commas, doubled quotes and newlines",
          "[engine][log]") {
  const std::string a = "x, \"y\"\nz", b = "plain";
  const auto rows = csv_rows(csv_field(a) + "," + csv_field(b) + "\n" + csv_field("") + ",1\r\n");
  REQUIRE(rows.size() == 2);
  CHECK(rows[0] == std::vector<std::string>{a, b});
  CHECK(rows[1] == std::vector<std::string>{"", "1"});
}

TEST_CASE("a CSV log describes its columns next to it, labels and units quoted",
          "[engine][log]") {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("aidrive_csv_columns_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "log.csv").string();
  CHECK(columns_path(path) == (dir / "log.columns.csv").string());
  {
    CsvLog log(path);
    log.describe({{"p.truth[2]", "yaw rate", "rad/s", "twist, wheel speeds"}, {"g.out[0]", "", "", ""}});
    log.header({"p.truth[2]", "g.out[0]"});
    log.row(0.0, {1.0, 2.0});
  }
  const auto cols = read_log_columns(path);
  REQUIRE(cols.size() == 2);
  CHECK(cols[0].name == "p.truth[2]");
  CHECK(cols[0].label == "yaw rate");
  CHECK(cols[0].unit == "rad/s");
  CHECK(cols[0].doc == "twist, wheel speeds");
  CHECK(cols[1].unit.empty());
  // The log itself is unchanged: a plain table of numbers under its one header line.
  CHECK(read_csv_log(path).column("p.truth[2]").at(0) == 1.0);
  std::filesystem::remove_all(dir);
}
