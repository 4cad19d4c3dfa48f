// The command verifier: HMAC-SHA256 against RFC 4231 and against tags that Python's hmac
// module computed (the expected tags below were made with
//   python3 -c 'import hmac,hashlib; print(hmac.new(bytes(range(32)), BODY.encode(),
//               hashlib.sha256).hexdigest())'
// never with this library); then a good datagram, a wrong key, a replayed counter, a
// flipped byte, a truncated, an oversized datagram, a NaN pose and a covariance that is not
// positive definite, each dropped and counted by its kind.
#include <gtest/gtest.h>

#include "pm/command/verifier.hpp"
#include "pm/common/params.hpp"

namespace pm::command {
namespace {

std::vector<std::uint8_t> testKey() {
  std::vector<std::uint8_t> k(32);
  for (int i = 0; i < 32; ++i) k[i] = static_cast<std::uint8_t>(i);
  return k;
}

const std::string kSetPose = "PMCMD1 7 SET_POSE 1.5 -2 0.25 0.01 0 0 0.01 0 0.0025";
const std::string kSetPoseTag = "df8ca1e880c750e990fa7467ec123bc28f9c908bda7335f1b66dbe599da73f22";
const std::string kRelocalise = "PMCMD1 8 RELOCALISE";
const std::string kRelocaliseTag =
    "2e4663509a99b534c5ce3f44588ec6e5e5575861b0963e314f858d4da525637e";
const std::string kSwitch =
    "PMCMD1 9 SWITCH_MAP NAME floor%202 3 4 1.5707963267948966 0.04 0 0 0.04 0 0.01";
const std::string kSwitchTag = "b0072fbe83ffef92435db94dcf150447d3b24782b233ac02d86db29fa0b4c96e";

std::string tagged(const std::string& body, const std::string& tag) {
  return body + " HMAC-SHA256 " + tag;
}

TEST(Hmac, Rfc4231Vectors) {
  // RFC 4231 test cases 1 and 2.
  EXPECT_EQ(toHex(hmacSha256(std::vector<std::uint8_t>(20, 0x0b), "Hi There")),
            "b0344c61d8db38535ca8afceaf0bf12b881dc200c9833da726e9376c2e32cff7");
  const std::string jefe = "Jefe";
  EXPECT_EQ(toHex(hmacSha256({jefe.begin(), jefe.end()}, "what do ya want for nothing?")),
            "5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843");
}

TEST(Hmac, SignsAsPythonsHmacModule) {
  EXPECT_EQ(signDatagram(kSetPose, testKey()), tagged(kSetPose, kSetPoseTag));
  EXPECT_EQ(signDatagram(kSwitch, testKey()), tagged(kSwitch, kSwitchTag));
}

TEST(CommandVerifier, AcceptsGoodDatagramsInCounterOrder) {
  CommandVerifier v(testKey());
  std::string why;
  auto d = v.accept(tagged(kSetPose, kSetPoseTag) + "\n", &why);
  ASSERT_TRUE(d) << why;
  EXPECT_EQ(d->counter, 7u);
  EXPECT_EQ(std::get<SetPose>(d->command).pose.pose.x, 1.5);
  d = v.accept(tagged(kRelocalise, kRelocaliseTag), &why);
  ASSERT_TRUE(d) << why;
  EXPECT_FALSE(std::get<Relocalise>(d->command).seed);
  d = v.accept(tagged(kSwitch, kSwitchTag), &why);
  ASSERT_TRUE(d) << why;
  const auto& m = std::get<SwitchMap>(d->command);
  EXPECT_EQ(m.map, "floor 2");
  EXPECT_EQ(m.pose->pose.theta, 1.5707963267948966);
  EXPECT_EQ(v.counters().accepted, 3u);
  EXPECT_EQ(v.counters().dropped(), 0u);
  EXPECT_EQ(v.lastCounter(), 9u);
}

TEST(CommandVerifier, WrongKeyIsCountedAndDropped) {
  std::vector<std::uint8_t> other = testKey();
  other[31] ^= 1;
  CommandVerifier v(other);
  std::string why;
  EXPECT_FALSE(v.accept(tagged(kSetPose, kSetPoseTag), &why));
  EXPECT_EQ(v.counters().bad_tag, 1u);
  EXPECT_NE(why.find("does not verify"), std::string::npos) << why;
  EXPECT_FALSE(v.lastCounter());
}

TEST(CommandVerifier, ReplayedAndStaleCountersAreCountedAndDropped) {
  CommandVerifier v(testKey());
  ASSERT_TRUE(v.accept(tagged(kRelocalise, kRelocaliseTag)));  // counter 8
  std::string why;
  EXPECT_FALSE(v.accept(tagged(kRelocalise, kRelocaliseTag), &why));  // the same again
  EXPECT_FALSE(v.accept(tagged(kSetPose, kSetPoseTag), &why));        // 7 < 8: stale
  EXPECT_EQ(v.counters().replayed, 2u);
  EXPECT_NE(why.find("not above the last accepted 8"), std::string::npos) << why;
  // A restart that kept the last counter refuses the capture as well.
  CommandVerifier after_restart(testKey(), 9);
  EXPECT_FALSE(after_restart.accept(tagged(kSwitch, kSwitchTag)));
  EXPECT_EQ(after_restart.counters().replayed, 1u);
}

TEST(CommandVerifier, EveryFlippedByteIsCountedAndDropped) {
  const std::string good = tagged(kSwitch, kSwitchTag);
  for (std::size_t i = 0; i < good.size(); ++i) {
    for (const std::uint8_t bit : {0x01, 0x20, 0x80}) {
      std::string bad = good;
      bad[i] = static_cast<char>(bad[i] ^ bit);
      CommandVerifier v(testKey());
      std::string why;
      EXPECT_FALSE(v.accept(bad, &why)) << "byte " << i << " bit " << int(bit);
      EXPECT_EQ(v.counters().accepted, 0u);
      EXPECT_EQ(v.counters().dropped(), 1u) << "byte " << i << ": " << why;
    }
  }
}

TEST(CommandVerifier, TruncatedDatagramsAreCountedAndDropped) {
  const std::string good = tagged(kSetPose, kSetPoseTag);
  for (std::size_t n = 0; n < good.size(); ++n) {
    CommandVerifier v(testKey());
    EXPECT_FALSE(v.accept(good.substr(0, n))) << n << " bytes";
    EXPECT_EQ(v.counters().missing_tag + v.counters().bad_tag, 1u) << n << " bytes";
  }
  CommandVerifier unkeyed;  // without a key the cut body itself is refused
  EXPECT_FALSE(unkeyed.accept(kSetPose.substr(0, kSetPose.size() - 7)));
  EXPECT_EQ(unkeyed.counters().malformed, 1u);
}

TEST(CommandVerifier, OversizedDatagramIsCountedAndDropped) {
  CommandVerifier v(testKey());
  const std::string body = kRelocalise + std::string(kMaxDatagramBytes, ' ');
  EXPECT_FALSE(v.accept(signDatagram(body, testKey())));
  EXPECT_EQ(v.counters().oversized, 1u);
}

TEST(CommandVerifier, NanPoseIsCountedAndDropped) {
  CommandVerifier v(testKey());
  const std::string body = "PMCMD1 10 SET_POSE nan -2 0.25 0.01 0 0 0.01 0 0.0025";
  std::string why;
  EXPECT_FALSE(v.accept(signDatagram(body, testKey()), &why));
  EXPECT_EQ(v.counters().malformed, 1u);
  EXPECT_NE(why.find("x_m 'nan'"), std::string::npos) << why;
}

TEST(CommandVerifier, CovarianceNotPositiveDefiniteIsCountedAndDropped) {
  CommandVerifier v(testKey());
  std::string why;
  // var(x) = var(y) = 0.01 but cov(x, y) = 0.02: a correlation of 2.
  EXPECT_FALSE(v.accept(
      signDatagram("PMCMD1 10 SET_POSE 1 2 0 0.01 0.02 0 0.01 0 0.0025", testKey()), &why));
  EXPECT_EQ(v.counters().invalid_pose, 1u);
  EXPECT_NE(why.find("not positive definite"), std::string::npos) << why;
  // A seeded relocalisation's covariance is checked as well.
  EXPECT_FALSE(
      v.accept(signDatagram("PMCMD1 11 RELOCALISE 1 2 0 0.01 0 0 0.01 0 -1", testKey()), &why));
  EXPECT_EQ(v.counters().invalid_pose, 2u);
  EXPECT_FALSE(v.lastCounter());
}

TEST(CommandVerifier, KeyedInputNeedsATagAndAnUnkeyedOneRefusesIt) {
  CommandVerifier keyed(testKey());
  EXPECT_FALSE(keyed.accept(kRelocalise));
  EXPECT_EQ(keyed.counters().missing_tag, 1u);
  CommandVerifier unkeyed;
  EXPECT_TRUE(unkeyed.accept(kRelocalise));
  EXPECT_FALSE(unkeyed.accept(tagged("PMCMD1 9 RELOCALISE", kRelocaliseTag)));
  EXPECT_EQ(unkeyed.counters().bad_tag, 1u);
  // An uppercase tag is another spelling of the same bytes: refused (one spelling).
  std::string upper = kRelocaliseTag;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  EXPECT_FALSE(keyed.accept(tagged(kRelocalise, upper)));
  EXPECT_EQ(keyed.counters().bad_tag, 1u);
}

TEST(CommandKey, ParsesHexKeysOf16To64Bytes) {
  auto k = parseKeyHex("  000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f\n");
  ASSERT_TRUE(k);
  EXPECT_EQ(*k, testKey());
  std::string why;
  EXPECT_FALSE(parseKeyHex("0001", &why));
  EXPECT_NE(why.find("2 bytes"), std::string::npos) << why;
  EXPECT_FALSE(parseKeyHex(std::string(130, 'a'), &why));
  EXPECT_FALSE(parseKeyHex(std::string(33, 'a'), &why));
  EXPECT_FALSE(parseKeyHex(std::string(31, 'a') + "g", &why));
  EXPECT_TRUE(parseKeyHex(std::string(32, 'A')));
}

// The keep hook sees every command that passed every check, before it is accepted; one it
// could not keep is refused and counted, and the last counter stays where it was.
TEST(CommandVerifier, ACommandWhoseCounterCannotBeKeptIsRefused) {
  std::vector<std::uint64_t> kept;
  bool can_keep = true;
  CommandVerifier v({}, std::uint64_t{4}, [&](std::uint64_t n, std::string* why) {
    if (!can_keep) *why = "disk full";
    if (can_keep) kept.push_back(n);
    return can_keep;
  });
  const auto body = [](std::uint64_t n) { return encodeDatagram({n, Relocalise{}}); };
  EXPECT_FALSE(v.accept(body(4)));  // replayed: never reaches the hook
  EXPECT_TRUE(v.accept(body(5)));
  can_keep = false;
  std::string why;
  EXPECT_FALSE(v.accept(body(6), &why));
  EXPECT_NE(why.find("disk full"), std::string::npos) << why;
  EXPECT_EQ(v.counters().unkept, 1u);
  EXPECT_EQ(v.lastCounter(), std::optional<std::uint64_t>(5));
  can_keep = true;
  EXPECT_TRUE(v.accept(body(6)));
  EXPECT_EQ(kept, (std::vector<std::uint64_t>{5, 6}));
  EXPECT_EQ(v.counters().accepted, 2u);
  EXPECT_EQ(v.counters().dropped(), 2u);
}

TEST(CommandInput, KeyRequiredBeyondLoopback) {
  CommandInputParams p;
  EXPECT_NO_THROW(p.validate());
  p.address = "0.0.0.0";
  try {
    p.validate();
    FAIL() << "no key beyond loopback was accepted";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.key(), "key_file");
  }
  p.key_file = "robot.key";
  try {  // a key without a counter file: a restart would accept a captured command again
    p.validate();
    FAIL() << "a key without a counter file was accepted";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.key(), "counter_file");
  }
  p.counter_file = "robot.counter";
  EXPECT_NO_THROW(p.validate());
  p.port = 0;  // any free port, as [odometry_in]'s
  EXPECT_NO_THROW(p.validate());
  p.port = 65536;
  EXPECT_THROW(p.validate(), ParamError);
  EXPECT_TRUE(isLoopbackAddress("127.0.0.1"));
  EXPECT_TRUE(isLoopbackAddress("127.1.2.3"));
  EXPECT_TRUE(isLoopbackAddress("::1"));
  EXPECT_TRUE(isLoopbackAddress("localhost"));
  EXPECT_FALSE(isLoopbackAddress("192.168.1.10"));
  EXPECT_FALSE(isLoopbackAddress("127.example.com"));
  EXPECT_FALSE(isLoopbackAddress("::"));
}

}  // namespace
}  // namespace pm::command
