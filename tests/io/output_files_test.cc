// The helpers the commands' output files share (io/output_files.h).
#include "io/output_files.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "core/common/error.h"

namespace wedgeshift {
namespace {

namespace fs = std::filesystem;

TEST(OutputFiles, WriteTextFileReplacesAndNamesTheFileOnError) {
  const fs::path dir = fs::temp_directory_path() / ("wedgeshift_output_files_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "a.txt").string();
  WriteTextFile(path, "first, longer text\n");
  WriteTextFile(path, "second\n");
  std::ifstream in(path);
  std::stringstream got;
  got << in.rdbuf();
  EXPECT_EQ(got.str(), "second\n");
  try {
    WriteTextFile((dir / "missing" / "b.txt").string(), "x");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing/b.txt: cannot write"), std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

TEST(OutputFiles, HtmlEscapeAndJsonNumbers) {
  EXPECT_EQ(HtmlEscape("a<b & \"c\" > 'd'"), "a&lt;b &amp; &quot;c&quot; &gt; &#39;d&#39;");
  EXPECT_EQ(HtmlEscape("plain"), "plain");
  EXPECT_EQ(JsonNumber(0.1).dump(), "0.1");
  EXPECT_TRUE(JsonNumber(std::numeric_limits<double>::quiet_NaN()).is_null());
  EXPECT_TRUE(JsonNumber(-HUGE_VAL).is_null());
  EXPECT_TRUE(JsonNumber<nlohmann::ordered_json>(HUGE_VAL).is_null());
  EXPECT_EQ(JsonNumber<nlohmann::ordered_json>(2.5).get<double>(), 2.5);
}

}  // namespace
}  // namespace wedgeshift
