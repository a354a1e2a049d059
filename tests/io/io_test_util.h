// Helpers shared by the pack_io tests: per-test scratch files and message assertions.
#pragma once
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "core/errors.h"

namespace iotest {

/// Directory of scratch files for the running test (unique per test, so ctest -j is safe).
inline std::string scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::filesystem::path d = std::filesystem::path(PACK_BINARY_DIR) / "tests" / "io_scratch" /
                            (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::create_directories(d);
  return d.string();
}

inline std::string scratch(const std::string& name) { return scratch_dir() + "/" + name; }

inline std::string data(const std::string& name) {
  return std::string(PACK_TEST_DATA) + "/io/" + name;
}

inline std::string write_text(const std::string& name, const std::string& text) {
  const std::string p = scratch(name);
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
  return p;
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// gzip-compresses `text` into `name` (any suffix: detection is by magic bytes).
inline std::string write_gzip(const std::string& name, const std::string& text) {
  const std::string p = scratch(name);
  gzFile g = gzopen(p.c_str(), "wb6");
  EXPECT_NE(g, nullptr);
  EXPECT_EQ(gzwrite(g, text.data(), static_cast<unsigned>(text.size())), static_cast<int>(text.size()));
  gzclose(g);
  return p;
}

/// Runs `f`, expects an exception of type E, and returns its message ("" if none).
template <class E = pack::InputError>
std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no exception thrown";
  return "";
}

/// Bit-for-bit equality of doubles (distinguishes -0.0, compares NaN payloads).
inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace iotest

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "message: " << (haystack)
