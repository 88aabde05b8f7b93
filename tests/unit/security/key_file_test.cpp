// Key files: generated with mode 0600, loaded back; missing, too open, malformed and all-zero
// keys refused with their reason.
#include "firmware/security/key_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace dp::security {
namespace {

class KeyFile : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = ::testing::TempDir() + "dpkeysXXXXXX";
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { (void)std::system(("rm -rf '" + dir_ + "'").c_str()); }
  std::string path(const char* name) const { return dir_ + "/" + name; }
  void write(const std::string& p, const std::string& text, mode_t mode) const {
    std::ofstream(p) << text;
    ASSERT_EQ(::chmod(p.c_str(), mode), 0);
  }
  std::string dir_;
};

TEST_F(KeyFile, GeneratedKeyIsOwnerOnlyAndLoadsBack) {
  const std::string p = path(kOperatorKeyName);
  KeyFileError why{};
  ASSERT_EQ(generate_key_file(p.c_str(), false, why), Status::kOk);
  struct stat st {};
  ASSERT_EQ(::stat(p.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777U, 0600U);
  AuthKey k{};
  ASSERT_EQ(load_key_file(p.c_str(), k, why), Status::kOk);
  EXPECT_TRUE(key_provisioned(k));
  // A second generate does not silently replace the key the nodes share.
  EXPECT_EQ(generate_key_file(p.c_str(), false, why), Status::kInvalidArgument);
  EXPECT_EQ(why, KeyFileError::kExists);
  AuthKey k2{};
  ASSERT_EQ(generate_key_file(p.c_str(), true, why), Status::kOk);
  ASSERT_EQ(load_key_file(p.c_str(), k2, why), Status::kOk);
  EXPECT_NE(k, k2);
}

TEST_F(KeyFile, RefusalsSayWhy) {
  AuthKey k{};
  KeyFileError why{};
  EXPECT_EQ(load_key_file(path("none.key").c_str(), k, why), Status::kInvalidArgument);
  EXPECT_EQ(why, KeyFileError::kMissing);

  const std::string good = "00112233445566778899aabbccddeeff\n";
  write(path("open.key"), good, 0644);
  EXPECT_EQ(load_key_file(path("open.key").c_str(), k, why), Status::kInvalidArgument);
  EXPECT_EQ(why, KeyFileError::kTooOpen);
  EXPECT_NE(std::string(to_string(why)).find("chmod 600"), std::string::npos);

  write(path("short.key"), "0011223344\n", 0600);
  EXPECT_EQ(load_key_file(path("short.key").c_str(), k, why), Status::kInvalidArgument);
  EXPECT_EQ(why, KeyFileError::kMalformed);

  write(path("zero.key"), std::string(32, '0') + "\n", 0600);
  EXPECT_EQ(load_key_file(path("zero.key").c_str(), k, why), Status::kInvalidArgument);
  EXPECT_EQ(why, KeyFileError::kNotProvisioned);

  write(path("hex.key"), "0011223344556677889gaabbccddeeff\n", 0600);
  EXPECT_EQ(load_key_file(path("hex.key").c_str(), k, why), Status::kInvalidArgument);
  EXPECT_EQ(why, KeyFileError::kMalformed);

  EXPECT_EQ(load_key_file(dir_.c_str(), k, why), Status::kInvalidArgument);
  EXPECT_EQ(why, KeyFileError::kNotRegular);
  EXPECT_FALSE(key_provisioned(k));  // untouched by every refusal

  write(path("good.key"), good, 0400);
  ASSERT_EQ(load_key_file(path("good.key").c_str(), k, why), Status::kOk);
  EXPECT_EQ(k[0], 0x00);
  EXPECT_EQ(k[15], 0xFF);
}

TEST_F(KeyFile, KeyPathJoinsAndRefusesOverflow) {
  std::array<char, 32> out{};
  ASSERT_TRUE(key_path("/etc/dpfw/keys", "dpfw.key", out.data(), out.size()));
  EXPECT_STREQ(out.data(), "/etc/dpfw/keys/dpfw.key");
  ASSERT_TRUE(key_path("/k/", "dpfw.key", out.data(), out.size()));
  EXPECT_STREQ(out.data(), "/k/dpfw.key");
  EXPECT_FALSE(key_path("/a/very/long/directory/name/here", "dpfw.key", out.data(), out.size()));
}

}  // namespace
}  // namespace dp::security
