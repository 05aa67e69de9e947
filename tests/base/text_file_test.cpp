#include "semex/base/text_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace semex {
namespace {

std::string Write(const std::string& name, const std::string& content) {
  const std::string path = (std::filesystem::temp_directory_path() / ("semex_text_file_" + name)).string();
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

std::string MessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(IsValidUtf8, AcceptsUtf8AndRefusesOverlongSurrogatesAndTruncatedForms) {
  EXPECT_TRUE(IsValidUtf8("plain ascii"));
  EXPECT_TRUE(IsValidUtf8("Küche, Flur \xE2\x80\x94 \xF0\x9F\x8F\xA0"));  // ü, an em dash, a 4-byte emoji
  EXPECT_FALSE(IsValidUtf8("\xC0\xAF"));          // an overlong '/'
  EXPECT_FALSE(IsValidUtf8("\xED\xA0\x80"));      // a surrogate
  EXPECT_FALSE(IsValidUtf8("\xF4\x90\x80\x80"));  // beyond U+10FFFF
  EXPECT_FALSE(IsValidUtf8("abc\xE2\x80"));       // cut short
  EXPECT_FALSE(IsValidUtf8("\xFF"));
}

TEST(ReadTextFile, ReadsWithinTheLimitAndNamesTheFileOtherwise) {
  const std::string ok = Write("ok.txt", "line 1\nline 2\n");
  EXPECT_EQ(ReadTextFile(ok, 100, "max_kb"), "line 1\nline 2\n");
  const std::string big = MessageOf([&] { ReadTextFile(ok, 5, "max_yaml_kb 0.005"); });
  EXPECT_NE(big.find(ok), std::string::npos);
  EXPECT_NE(big.find("max_yaml_kb"), std::string::npos);
  const std::string nul = Write("nul.txt", std::string("a\nb\0c", 5));
  EXPECT_NE(MessageOf([&] { ReadTextFile(nul, 100, "x"); }).find("line 2"), std::string::npos);
  EXPECT_NE(MessageOf([&] { ReadTextFile("/nonexistent/semex.txt", 100, "x"); }).find("no such file"), std::string::npos);
  EXPECT_NE(MessageOf([&] { ReadTextFile(std::filesystem::temp_directory_path().string(), 100, "x"); }).find("directory"), std::string::npos);
}

TEST(GetLineBounded, SplitsLinesAndRefusesOneLongerThanTheLimit) {
  std::istringstream in("ab\ncde\n\nlast");
  std::string line;
  std::vector<std::string> lines;
  int no = 0;
  while (GetLineBounded(in, &line, 10, "log", ++no, "max_line")) lines.push_back(line);
  EXPECT_EQ(lines, (std::vector<std::string>{"ab", "cde", "", "last"}));
  std::istringstream longer("short\nmuch too long\n");
  EXPECT_TRUE(GetLineBounded(longer, &line, 5, "log", 1, "max_line"));
  const std::string m = MessageOf([&] { GetLineBounded(longer, &line, 5, "log", 2, "max_line"); });
  EXPECT_NE(m.find("line 2"), std::string::npos);
  EXPECT_NE(m.find("max_line"), std::string::npos);
  EXPECT_EQ(LineOf("a\nb\nc", 4), 3);
}

}  // namespace
}  // namespace semex
