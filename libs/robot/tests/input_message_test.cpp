// The odometry/compass line format: valid lines parse to their numbers; every kind of
// bad input is classified, counted and dropped; random and mutated bytes never crash.
#include <gtest/gtest.h>

#include <random>

#include "pm/robot/input_message.hpp"

namespace pm::robot {
namespace {

TEST(InputLine, ValidOdometryAndCompass) {
  ParseResult r = parseInputLine("PMO1 7 1000.25 1.5 -2 0.25\n");
  ASSERT_EQ(r.outcome, ParseOutcome::kOk) << r.why;
  EXPECT_EQ(r.message.kind, InputMessage::Kind::kOdometry);
  EXPECT_EQ(r.message.sequence, 7u);
  EXPECT_EQ(r.message.t_s, 1000.25);
  EXPECT_EQ(r.message.odometry.x, 1.5);
  EXPECT_EQ(r.message.odometry.y, -2.0);
  EXPECT_EQ(r.message.odometry.theta, 0.25);
  r = parseInputLine("PMC1 8 1000.5 -3.0\r\n");
  ASSERT_EQ(r.outcome, ParseOutcome::kOk) << r.why;
  EXPECT_EQ(r.message.kind, InputMessage::Kind::kCompass);
  EXPECT_EQ(r.message.heading_rad, -3.0);
}

TEST(InputLine, FormatParsesBack) {
  InputMessage m;
  m.sequence = 123;
  m.t_s = 1234.5;
  m.odometry = {1.25, 2.5, -0.75};
  const ParseResult r = parseInputLine(formatInputLine(m));
  ASSERT_EQ(r.outcome, ParseOutcome::kOk);
  EXPECT_EQ(r.message.odometry.y, 2.5);
}

TEST(InputLine, ClassifiesBadInput) {
  const struct {
    const char* line;
    ParseOutcome want;
  } cases[] = {
      {"", ParseOutcome::kGarbage},
      {"hello", ParseOutcome::kGarbage},
      {"PMO2 1 1 1 1 1", ParseOutcome::kGarbage},
      {"PMO1 1 1 1 1 1\x01", ParseOutcome::kGarbage},
      {"PMO1 1 1 1 1", ParseOutcome::kMalformed},         // a field short
      {"PMO1 1 1 1 1 1 1", ParseOutcome::kMalformed},     // a field too many
      {"PMO1  1 1 1 1 1", ParseOutcome::kMalformed},      // two spaces
      {"PMO1 -1 1 1 1 1", ParseOutcome::kMalformed},      // negative sequence
      {"PMO1 1 1 1 1 x", ParseOutcome::kMalformed},
      {"PMO1 1 1 nan 1 1", ParseOutcome::kMalformed},
      {"PMO1 1 1 inf 1 1", ParseOutcome::kMalformed},
      {"PMO1 1 1 1e7 1 1", ParseOutcome::kMalformed},     // beyond 1e6 m
      {"PMO1 1 -5 1 1 1", ParseOutcome::kMalformed},      // negative time
      {"PMO1 1 1 1.5.2 1 1", ParseOutcome::kMalformed},
      {"PMC1 1 1", ParseOutcome::kMalformed},
      {"PMC1 1 1 1e9", ParseOutcome::kMalformed},
      {"PMO1 99999999999999999999 1 1 1 1", ParseOutcome::kMalformed},  // > 2^63
  };
  for (const auto& c : cases) {
    EXPECT_EQ(parseInputLine(c.line).outcome, c.want) << "'" << c.line << "'";
  }
  EXPECT_EQ(parseInputLine(std::string(201, 'P')).outcome, ParseOutcome::kOversized);
  EXPECT_EQ(parseInputLine("PMO1 1 1 1 1 " + std::string(190, '1')).outcome,
            ParseOutcome::kOversized);
}

TEST(InputFilter, DropsReplayedAndCountsEverything) {
  InputFilter f;
  EXPECT_TRUE(f.accept("PMO1 1 10 0 0 0"));
  EXPECT_TRUE(f.accept("PMO1 2 10.1 0.1 0 0"));
  EXPECT_FALSE(f.accept("PMO1 2 10.1 0.1 0 0"));  // duplicate
  EXPECT_FALSE(f.accept("PMO1 1 10 0 0 0"));      // old one again
  EXPECT_FALSE(f.accept("PMO1 3 9 0 0 0"));       // newer number, older time
  EXPECT_TRUE(f.accept("PMC1 1 10 0.5"));         // compass counts on its own
  EXPECT_FALSE(f.accept("garbage"));
  EXPECT_FALSE(f.accept("PMO1 4 x 0 0 0"));
  EXPECT_FALSE(f.accept(std::string(300, 'a')));
  EXPECT_TRUE(f.accept("PMO1 10 11 0.2 0 0"));    // gaps in the numbering are fine
  const InputCounters& c = f.counters();
  EXPECT_EQ(c.received, 10u);
  EXPECT_EQ(c.accepted, 4u);
  EXPECT_EQ(c.replayed, 3u);
  EXPECT_EQ(c.garbage, 1u);
  EXPECT_EQ(c.malformed, 1u);
  EXPECT_EQ(c.oversized, 1u);
  EXPECT_EQ(c.accepted + c.dropped(), c.received);
}

TEST(InputFilter, RandomAndMutatedBytesAreCountedNeverCrash) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> byte(0, 255), len(0, 260);
  InputFilter f;
  for (int i = 0; i < 20000; ++i) {
    std::string b(static_cast<std::size_t>(len(rng)), '\0');
    for (char& c : b) c = static_cast<char>(byte(rng));
    f.accept(b);
  }
  // Mutations of a valid line: one byte changed, inserted or removed.
  const std::string good = "PMO1 5 100.5 1.25 -0.5 0.125";
  std::uniform_int_distribution<std::size_t> pos(0, good.size() - 1);
  for (int i = 0; i < 20000; ++i) {
    std::string b = good;
    const int op = i % 3;
    if (op == 0) b[pos(rng)] = static_cast<char>(byte(rng));
    if (op == 1) b.insert(b.begin() + static_cast<long>(pos(rng)), static_cast<char>(byte(rng)));
    if (op == 2) b.erase(pos(rng), 1);
    const auto m = f.accept(b);
    if (m) {  // a mutation may still be a valid line: then it holds finite, bounded numbers
      EXPECT_TRUE(std::isfinite(m->odometry.x) && std::abs(m->odometry.x) <= 1e6);
    }
  }
  const InputCounters& c = f.counters();
  EXPECT_EQ(c.received, 40000u);
  EXPECT_EQ(c.accepted + c.dropped(), c.received);
  EXPECT_GT(c.garbage, 0u);
  EXPECT_GT(c.malformed, 0u);
  EXPECT_GT(c.oversized, 0u);
  EXPECT_GT(c.replayed, 0u);  // valid mutations after the first carry sequence <= 5 mostly
}

}  // namespace
}  // namespace pm::robot
